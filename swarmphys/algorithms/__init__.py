"""The algorithms: they see robots only through bearings, neighbour ids and touch events."""

from .coverage import CoveragePlanner, Expansion, Outcome
from .rips import rips_complex

__all__ = ["CoveragePlanner", "Expansion", "Outcome", "rips_complex"]
