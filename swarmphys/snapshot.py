"""What the renderer sees of a run: frozen copies of the physics state at one instant.

The simulation builds a :class:`Snapshot` every K physics steps; renderers read it and
never touch the world or the planner.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DispatchView", "EdgeKind", "Snapshot", "StopRequested"]


class StopRequested(Exception):
    """Raised by a snapshot sink (the live window's q, Esc or close) to end the run now.

    The run catches it and ends incomplete with ``incomplete_reason = "stopped by the user"``;
    its outputs (state file, video so far) are written whole as for any other end.
    """


class EdgeKind:
    """Edge colours of the thesis figures (9.1): fence red, obstacle blue, normal black, frozen green."""

    NORMAL = 0
    FENCE = 1  # a side with no 2-simplex that is still open for expansion
    OBSTACLE = 2  # a side with no 2-simplex that was tried and found blocked
    FROZEN = 3  # far from the frontier: no computation happens there (forgetting factor)


@dataclass(frozen=True)
class DispatchView:
    """The dispatch phase at one instant (world frame): the event, the group and its cars."""

    event: tuple[float, float]  # mu_E
    lam: float  # lambda_E
    support: float  # R_E: the intensity field is drawn out to here
    phase: str  # "detect", "drive", "done", ...
    leader: int = -1  # robot id of A_0, or -1
    group: tuple[int, ...] = ()  # robot ids of the group (leader first)
    targets: tuple[tuple[float, float], ...] = ()  # where the cars go
    moved_from: tuple[tuple[float, float], ...] = ()  # nominal corners of targets that moved
    cars: tuple[int, ...] = ()  # robot ids driven as cars
    steering: tuple[float, ...] = ()  # gamma of each car (rad)
    trails: tuple[np.ndarray, ...] = ()  # (k, 2) path driven so far, one per car
    routes: tuple[tuple[tuple[float, float], ...], ...] = ()  # planned waypoints, one per car


@dataclass(frozen=True)
class Snapshot:
    time: float  # simulated seconds
    step: int  # physics steps so far
    cycle: int  # deployment cycles so far
    ids: np.ndarray  # (n,) int robot ids
    positions: np.ndarray  # (n, 2) float true centres, world frame
    angles: np.ndarray  # (n,) float headings (rad)
    alive: np.ndarray  # (n,) bool
    base: np.ndarray  # (n,) bool: robot is a base station
    moving: np.ndarray  # (n,) bool: robot is being driven right now
    edges: np.ndarray  # (m, 2) int indices into ids (not ids themselves)
    edge_kinds: np.ndarray  # (m,) int EdgeKind
    just_placed: int  # robot id placed in the last cycle, or -1
    radius: float  # R
    visibility: float  # r_v
    coverage: float  # coverage fraction so far (nan when not measured)
    caption: str = ""  # extra text (e.g. "complete")
    computing: int = -1  # robots that took part in the computation this cycle (-1: not reported)
    # uncovered regions of free space at the end of a run, each as its outline rings (world
    # coordinates, the outer ring first); the final frame hatches them
    unreached: tuple[tuple[np.ndarray, ...], ...] = ()
    dispatch: DispatchView | None = None  # set during the dispatch phase after coverage
