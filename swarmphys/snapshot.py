"""What the renderer sees of a run: frozen copies of the physics state at one instant.

The simulation builds a :class:`Snapshot` every K physics steps; renderers read it and
never touch the world or the planner.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["EdgeKind", "Snapshot"]


class EdgeKind:
    """Edge colours of the thesis figures (9.1): fence red, obstacle blue, normal black, frozen green."""

    NORMAL = 0
    FENCE = 1  # a side with no 2-simplex that is still open for expansion
    OBSTACLE = 2  # a side with no 2-simplex that was tried and found blocked
    FROZEN = 3  # far from the frontier: no computation happens there (forgetting factor)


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
