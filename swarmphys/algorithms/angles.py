"""Angles as the robots measure them: bearings wrapped to one turn (7.2.1)."""

from __future__ import annotations

import math

__all__ = ["wrap_angle"]


def wrap_angle(a: float) -> float:
    """Wrap an angle to [-pi, pi) (7.2.1)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi
