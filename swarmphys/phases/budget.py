"""Every run ends: the coverage phase's budget of robots, cycles, cycles without progress and
wall time. Unset limits follow the floor's area bound, generously enough that no run that would
finish is cut (the bundled floors end within 3 x their bound and 12 cycles a robot)."""

from __future__ import annotations

from dataclasses import dataclass

from swarmphys.scenario.spec import CoverageParams

__all__ = ["Budget", "budget_for"]

ROBOTS_PER_BOUND = 10  # default robot cap: this many times the area bound ...
MIN_ROBOT_CAP = 100  # ... but at least this many
CYCLES_PER_ROBOT = 20  # default cycle cap: this many cycles a robot of the cap, plus CYCLES_EXTRA
CYCLES_EXTRA = 100
STALL_PER_ROBOT = 4  # default: this many cycles a robot of the cap without progress end the run
WALL_BASE_S = 600.0  # default wall-time cap: this many seconds plus WALL_PER_BOUND_S a robot of the bound
WALL_PER_BOUND_S = 0.5


@dataclass(frozen=True)
class Budget:
    """The limits of one coverage phase (all set)."""

    max_robots: int
    max_cycles: int
    stall_cycles: int
    max_wall_s: float

    def exceeded(self, deployed: int, cycle: int, stalled: int, wall_s: float) -> str | None:
        """Why the run must end now (the incomplete_reason), or None while it is within budget."""
        if deployed >= self.max_robots:
            return f"max_robots ({self.max_robots}) reached with the fence still open"
        if cycle > self.max_cycles:
            return f"cycle limit ({self.max_cycles}) reached"
        if stalled >= self.stall_cycles:
            return f"no progress in {self.stall_cycles} cycles (no robot placed, no fence item closed)"
        if wall_s > self.max_wall_s:
            return f"wall-time limit ({self.max_wall_s:g} s) reached"
        return None


def budget_for(cov: CoverageParams, bound_area: float, max_cycles: int | None = None) -> Budget:
    """The budget of a run: the scenario's limits, the unset ones derived from the area bound;
    `max_cycles` (an API argument) overrides the scenario's."""
    robots = cov.max_robots or max(MIN_ROBOT_CAP, ROBOTS_PER_BOUND * round(bound_area))
    cycles = max_cycles or cov.max_cycles or CYCLES_PER_ROBOT * robots + CYCLES_EXTRA
    stall = cov.stall_cycles or STALL_PER_ROBOT * robots
    wall = cov.max_wall_s or WALL_BASE_S + WALL_PER_BOUND_S * bound_area
    return Budget(robots, cycles, stall, wall)
