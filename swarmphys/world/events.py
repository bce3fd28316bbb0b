"""The event function of 7.6.1: a Gaussian intensity field with A_E = lambda I (eq. 7.5 / 7.6).

An event E is a point mu_E with an amplitude lambda_E > 0 and a detection threshold F_E: robots
read the intensity f_E at their own place, zero where f_E < F_E (outside the support radius
R_E). The inverse of eq. 7.6 turns an intensity into the distance from the event, which is all
the metric information the event gives the robots (8.3.2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from swarmphys.algorithms.intensity import distance_for, peak

__all__ = ["Event", "distance_for", "peak", "support_radius"]

Point = tuple[float, float]


def support_radius(lam: float, threshold: float) -> float:
    """R_E of 7.6.1: the radius at which f_E falls to the threshold F_E (the printed formula with
    min f_E = F_E); 0 when F_E is the peak, undefined (ValueError) above it."""
    if threshold > peak(lam):
        raise ValueError(f"threshold {threshold:g} is above the peak lambda / 2 pi = {peak(lam):g}")
    return distance_for(lam, threshold)


@dataclass(frozen=True)
class Event:
    """An event at mu_E with A_E = lambda I and detection threshold F_E (7.6.1)."""

    at: Point
    lam: float = 1.0
    threshold: float = 0.001

    @property
    def peak(self) -> float:
        return peak(self.lam)

    @property
    def radius(self) -> float:
        """R_E: beyond it the event cannot be detected."""
        return support_radius(self.lam, self.threshold)

    def intensity(self, p: Point) -> float:
        """f_E at p (eq. 7.6): lambda / 2 pi exp(-lambda r^2 / 2) within R_E, else 0."""
        r2 = (p[0] - self.at[0]) ** 2 + (p[1] - self.at[1]) ** 2
        f = self.peak * math.exp(-0.5 * self.lam * r2)
        return f if f >= self.threshold else 0.0

    def gradient(self, p: Point) -> tuple[float, float]:
        """grad f_E at p: -lambda f_E(p) (p - mu_E), pointing at the event.

        7.6.1 prints 2 lambda f_E (z - mu_E), which has the wrong sign (it would point away
        from the maximum) and a spurious factor 2 (d/dz of -lambda |z - mu|^2 / 2 is
        -lambda (z - mu)); the general-A formula above it is garbled the same way.
        """
        f = self.intensity(p)
        return (-self.lam * f * (p[0] - self.at[0]), -self.lam * f * (p[1] - self.at[1]))
