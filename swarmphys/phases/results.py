"""What a run returns: the final network (true positions), its figures and the dispatch part."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from swarmphys.scenario.spec import Scenario
from swarmphys.snapshot import Snapshot

__all__ = ["STOPPED", "CoverageResult", "Robot"]

STOPPED = "stopped by the user"  # incomplete_reason of a run a snapshot sink ended (StopRequested)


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

    @property
    def complete(self) -> bool:
        return bool(self.metrics["complete"])

    @property
    def stopped(self) -> bool:
        """The user ended the run (the live window's q) during coverage or dispatch."""
        return self.metrics["incomplete_reason"] == STOPPED or bool((self.dispatch or {}).get("stopped"))

    @property
    def events_handled(self) -> bool:
        """Every event was dispatched and every car reached its target (True without events)."""
        if self.stopped:
            return False
        events = (self.dispatch or {}).get("events", [])
        return all(e["status"] == "dispatched" and all(e["reached"].values()) for e in events)

    def positions(self) -> np.ndarray:
        return np.array([(r.x, r.y) for r in self.robots if r.alive], dtype=float).reshape(-1, 2)
