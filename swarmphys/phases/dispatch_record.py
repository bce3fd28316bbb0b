"""An event's entry in the state file's "dispatch" part (formats.md), rounded as it is written."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from swarmphys.algorithms.localisation import Localisation, Pose, compose, invert
from swarmphys.scenario.spec import DispatchParams, EventSpec
from swarmphys.world.events import Event

__all__ = ["new_entry", "pose_list", "record_localisation", "rounded"]


def rounded(x: float) -> float:
    """A figure as the state file holds it (6 decimals)."""
    return round(float(x), 6)


def pose_list(p: Pose) -> list[float]:
    return [rounded(p.x), rounded(p.y), rounded(p.theta)]


def new_entry(
    index: int, spec: EventSpec, event: Event, appear: float, started: float, params: DispatchParams
) -> dict[str, Any]:
    """The event's entry in the state file, with the keys of formats.md (filled as it goes)."""
    return {
        "event": index,
        "at": [rounded(spec.at[0]), rounded(spec.at[1])],
        "lambda": spec.lam,
        "threshold": spec.threshold,
        "after": spec.after,
        "appeared_s": rounded(appear),
        "started_s": rounded(started),
        "support_radius": rounded(event.radius),
        "status": "",
        "leader": None,
        "robots": [],
        "localised": {},
        "true": {},
        "targets": {},
        "final": {},
        "reached": {},
        "time_s": 0.0,
        "links_left": None,
        "connected": None,
        "law": params.law,
        "route": params.route,
    }


def record_localisation(
    entry: dict[str, Any], loc: Localisation, group: Sequence[int], truth: Mapping[int, Pose]
) -> None:
    """`localised` as the robots computed it, `true` from the world, and (ground truth) how
    far apart they are, unrounded for the noise study."""
    entry["localised"] = {str(r): pose_list(loc.poses[r]) for r in group}
    entry["true"] = {str(r): pose_list(truth[r]) for r in group}
    to_leader = invert(truth[loc.leader])
    errors = {}
    for r in group:
        t, p = compose(to_leader, truth[r]), loc.poses[r]
        errors[r] = (
            math.hypot(p.x - t.x, p.y - t.y),
            abs(math.remainder(p.theta - t.theta, 2 * math.pi)),
        )
    entry["localisation_errors"] = {
        str(r): [float(f"{a:.4g}"), float(f"{b:.4g}")] for r, (a, b) in errors.items()
    }
    entry["localisation_error"] = float(f"{max(a for a, _ in errors.values()):.4g}")
    entry["heading_error"] = float(f"{max(b for _, b in errors.values()):.4g}")
