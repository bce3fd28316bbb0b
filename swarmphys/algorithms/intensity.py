"""What an event's intensity tells a robot (7.6.1, 8.3.2): the distance from the event, by
inverting the Gaussian intensity field of eq. 7.6 (A_E = lambda I)."""

from __future__ import annotations

import math

__all__ = ["distance_for", "peak"]


def peak(lam: float) -> float:
    """The maximum of eq. 7.6, at the centre: sqrt(det A_E) / 2 pi = lambda / 2 pi."""
    return lam / (2.0 * math.pi)


def distance_for(lam: float, intensity: float) -> float:
    """The inverse of eq. 7.6: the distance r at which f_E(r) = intensity (0 < intensity <= peak).

    r = sqrt(-2 / lambda * ln(2 pi f / lambda)); an intensity above the peak (noise) reads as 0.
    """
    if intensity <= 0.0:
        raise ValueError(f"the intensity must be positive to give a distance, got {intensity!r}")
    return math.sqrt(max(0.0, -2.0 / lam * math.log(intensity / peak(lam))))
