"""What lies round one robot where it stands: the shapes of one pymunk point query, which a
step's touch, wall-normal, neck and sweep tests each filter by their own distance, with each
shape's normal computed once.

pymunk returns the shapes of a larger query in the same order as those of a smaller one at the
same point (its bounding-box tree is walked in one fixed order, and a shape is reported when its
distance is below the query's), so every filtered list is exactly what its own query would give.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import pymunk

__all__ = ["Near", "NearKey"]

Vector = tuple[float, float]
NearKey = tuple[float, float, pymunk.ShapeFilter]  # where the robot stood, and its filter


@dataclass(slots=True)
class Near:
    """The walls and bodies closer than `reach` to a robot's centre `p` (its own filter)."""

    key: NearKey
    p: pymunk.Vec2d
    reach: float
    hits: list[pymunk.PointQueryInfo]
    away: Callable[[pymunk.Shape, pymunk.Vec2d], Vector]  # the unit normal from a shape toward p
    _normals: dict[int, Vector] = field(default_factory=dict)

    def within(self, distance: float, kind: int | None = None) -> list[int]:
        """Indices of the hits closer than `distance` (only shapes of collision type `kind`)."""
        assert distance <= self.reach, "a filter never reaches beyond its query"
        return [
            k
            for k, h in enumerate(self.hits)
            if h.distance < distance and (kind is None or h.shape.collision_type == kind)
        ]

    def normal(self, k: int) -> Vector:
        """Unit vector from hit k's nearest point toward p (computed once)."""
        n = self._normals.get(k)
        if n is None:
            n = self._normals[k] = self.away(self.hits[k].shape, self.p)
        return n
