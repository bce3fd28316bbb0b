"""The algorithms: they see robots only through bearings, neighbour ids, touch events, event
intensities and odometry (what the sensors report), never coordinates."""

from swarmphys.algorithms.coverage import CoveragePlanner, Expansion, Outcome
from swarmphys.algorithms.rips import rips_complex

__all__ = ["CoveragePlanner", "Expansion", "Outcome", "rips_complex"]
