"""The one-line human summary of a finished run that `swarmphys run` prints (stderr)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["summary_line"]


def _event_clause(e: Mapping[str, Any]) -> str:
    """One event of the dispatch phase, as the summary tells it."""
    at = f"event ({e['at'][0]:g}, {e['at'][1]:g})"
    if e["status"] == "not sensed":
        return f"{at}: no robot senses it (support radius {e['support_radius']:g}): nothing dispatched"
    if e["status"] == "not seen":
        return f"{at}: {e['sensed_by']} robots sense it but none sees it: nothing dispatched"
    if e["status"] == "too few robots":
        return f"{at}: only the leader {e['leader']} qualifies: nothing dispatched"
    reached = sum(1 for v in e["reached"].values() if v)
    touches = sum(e["wall_touches"].values())
    stayed = f", {len(e['stayed'])} stayed (no room on the circle)" if e.get("stayed") else ""
    return (
        f"{at}: {len(e['robots'])} robots (leader {e['leader']}), {reached}/{len(e['reached'])} reached"
        f" in {e['time_s']:.1f} s{stayed}, {touches} wall touches, links left {e['links_left']}, "
        + ("network connected" if e["connected"] else f"network SPLIT into {e['components']}")
    )


def summary_line(
    name: str, m: Mapping[str, Any], video: str | None = None, dispatch: Mapping[str, Any] | None = None
) -> str:
    """`<name>: <verdict>; robots ...; coverage ...; cycles, physics steps, wall time[; video]`.

    The verdict is the algorithm's own (its fence is empty, or why it stopped); the figures
    after it are ground truth, so a disagreement between the two shows on the same line.
    """
    verdict = "complete" if m["complete"] else f"INCOMPLETE ({m['incomplete_reason']})"
    parts = [
        f"{name}: {verdict}",
        f"robots {m['robots']} (area bound {m['bound_area']}, ratio {m['ratio']:.3f})",
        f"coverage {m['coverage_fraction']:.4f}",
        f"{m['steps']} cycles, {m['physics_steps']} physics steps, {m['wall_time_s']:.2f} s",
    ]
    parts += [_event_clause(e) for e in (dispatch or {}).get("events", [])]
    if video:
        parts.append(f"video {video}")
    return "; ".join(parts)
