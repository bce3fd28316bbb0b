"""What a run returns: the final network (true positions), its figures and the dispatch part."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from swarmphys.scenario.spec import Scenario
from swarmphys.snapshot import Snapshot

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = [
    "CYCLE_COLUMNS",
    "DEFAULT_MIN_COVERAGE",
    "INTERRUPTED",
    "ROBOT_COLUMNS",
    "STOPPED",
    "TOUCH_COLUMNS",
    "CoverageResult",
    "Robot",
    "Trajectories",
    "goal_verdict",
]

STOPPED = "stopped by the user"  # incomplete_reason of a run a snapshot sink ended (StopRequested)
INTERRUPTED = "interrupted"  # incomplete_reason of a run Ctrl-C ended (its outputs are still whole)
DEFAULT_MIN_COVERAGE = 0.99  # the goal: at least this fraction of the reachable free space covered


# The tables of a run's trajectories (swarmphys/trajectories.py records and writes them).
ROBOT_COLUMNS = ("time", "step", "phase", "id", "x", "y", "heading", "alive", "moving")
CYCLE_COLUMNS = ("cycle", "robots", "fence_items", "computing")
TOUCH_COLUMNS = ("time", "step", "robot", "sensor", "kind", "other")


@dataclass(frozen=True)
class Trajectories:
    """The three tables of a run as rows (tuples in the order of the *_COLUMNS constants)."""

    robots: tuple[tuple[Any, ...], ...]
    cycles: tuple[tuple[Any, ...], ...]
    touches: tuple[tuple[Any, ...], ...]

    def frames(self) -> dict[str, pd.DataFrame]:
        """The tables as pandas DataFrames ("robots", "cycles", "touches"; pandas: the sweep extra)."""
        from swarmphys.extras import require

        require("sweep", "trajectories as DataFrames")
        import pandas as pd

        return {
            "robots": pd.DataFrame(list(self.robots), columns=list(ROBOT_COLUMNS)),
            "cycles": pd.DataFrame(list(self.cycles), columns=list(CYCLE_COLUMNS)),
            "touches": pd.DataFrame(list(self.touches), columns=list(TOUCH_COLUMNS)),
        }


@dataclass(frozen=True)
class Robot:
    """One robot at the end of coverage, where it really stands (ground truth)."""

    id: int
    x: float
    y: float
    base_station: bool
    alive: bool = True


@dataclass(frozen=True)
class CoverageResult:
    """What a run returns: the final network (true positions) and its figures.

    `metrics` is the state file's "metrics" object as it is written (its keys depend on the run:
    several base stations, a relaxed junction and the ground-truth assessment add theirs)."""

    scenario: Scenario
    robots: tuple[Robot, ...]
    edges: tuple[tuple[int, int], ...]
    metrics: dict[str, Any]
    seed: int
    final: Snapshot | None = None
    dispatch: dict[str, Any] | None = None  # the state file's "dispatch" part, when events ran
    last: Snapshot | None = None  # the last frame of the dispatch phase, when events ran
    min_coverage: float = DEFAULT_MIN_COVERAGE  # the coverage the run's goal asks for (`ok`)
    trajectories: Trajectories | None = None  # robot paths, cycles and touches, when recorded
    # (physics steps at its end, robots placed) of each deployment cycle: where a video may hurry
    cycles: tuple[tuple[int, int], ...] = ()
    stop_reason: str | None = None  # why a stop request ended coverage (any reason a hook gave)

    @property
    def complete(self) -> bool:
        return bool(self.metrics["complete"])

    @property
    def stopped(self) -> bool:
        """A stop request ended the run (the live window's q, Ctrl-C or a `stop` hook's reason)
        during coverage or dispatch."""
        return (
            self.stop_reason is not None
            or self.metrics["incomplete_reason"] in (STOPPED, INTERRUPTED)
            or bool((self.dispatch or {}).get("stopped"))
        )

    @property
    def interrupted(self) -> bool:
        """Ctrl-C ended the run (coverage or dispatch)."""
        return INTERRUPTED in (self.metrics["incomplete_reason"], (self.dispatch or {}).get("stopped"))

    @property
    def ok(self) -> bool:
        """The run reached its goal: fence empty, the reachable free space covered to at least
        `min_coverage` (ground truth), every event dispatched and every car at its target."""
        return goal_verdict(self.metrics, self.dispatch, self.min_coverage)[0]

    @property
    def why_not(self) -> str:
        """Why the run missed its goal ("" when `ok`)."""
        return goal_verdict(self.metrics, self.dispatch, self.min_coverage)[1]

    def positions(self) -> np.ndarray:
        return np.array([(r.x, r.y) for r in self.robots if r.alive], dtype=float).reshape(-1, 2)


def goal_verdict(
    metrics: dict[str, Any], dispatch: dict[str, Any] | None, min_coverage: float
) -> tuple[bool, str]:
    """(ok, why not) of a run from its state-file parts: the algorithm's verdict first, then the
    measured coverage of what robots can reach, then the events."""
    if not metrics["complete"]:
        return False, str(metrics["incomplete_reason"])
    covered = float(metrics.get("coverage_reachable", metrics["coverage_fraction"]))
    if covered < min_coverage:
        return False, (
            f"coverage {100 * covered:.1f} % of the reachable free space, below the goal of "
            f"{100 * min_coverage:g} %"
        )
    d = dispatch or {}
    if d.get("stopped"):
        return False, f"dispatch {d['stopped']}"
    for k, e in enumerate(d.get("events", []), 1):
        if e["status"] != "dispatched":
            return False, f"event {k}: {e['status']}"
        short = sum(1 for v in e["reached"].values() if not v)
        if short:
            return False, f"event {k}: {short} of {len(e['reached'])} cars short of their targets"
    return True, ""
