"""The one-line human summary of a finished run that `swarmphys run` prints (on stdout)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from swarmphys.phases.results import DEFAULT_MIN_COVERAGE

__all__ = ["certificate_clause", "summary_line", "verdict"]


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def verdict(m: Mapping[str, Any]) -> str:
    """The algorithm's verdict, corrected by ground truth where the two disagree.

    "complete" means the fence is empty. When reachable free space stayed uncovered anyway, the
    verdict says so ("fence empty; 43.5 % covered: 14 unreached regions, 540 m^2"); free space
    that no robot could reach (9.3) is named, not hidden ("complete (12.0 m^2 unreachable)").
    """
    if not m["complete"]:
        return f"INCOMPLETE ({m['incomplete_reason']})"
    lost = float(m.get("unreachable_area") or 0.0)
    missed = [r for r in m.get("unreached", ()) if r["area"] - r["unreachable"] > 1e-9]
    if missed:
        area = sum(r["area"] for r in missed)
        text = (
            f"fence empty; {100 * m['coverage_fraction']:.1f} % covered: "
            f"{_plural(len(missed), 'unreached region')}, {area:.1f} m^2"
        )
        return text + (f" ({lost:.1f} m^2 of free space unreachable)" if lost > 0 else "")
    return f"complete ({lost:.1f} m^2 unreachable)" if lost > 0 else "complete"


def _covered(m: Mapping[str, Any]) -> float:
    """The measured coverage of what robots can reach (of all free space where all is reachable)."""
    return float(m.get("coverage_reachable", m["coverage_fraction"]))


def certificate_clause(m: Mapping[str, Any], min_coverage: float = DEFAULT_MIN_COVERAGE) -> str | None:
    """What the Betti numbers of the Rips complex say against the floor's holes. De Silva and
    Ghrist's certificate (b0 = 1 and b1 = floor holes: no coverage hole) holds only where the
    network's fence lies on the floor's boundary: it is claimed only for a run whose fence is
    empty and whose measured coverage reached the goal; otherwise the clause says why not."""
    if "betti" not in m or "floor_holes" not in m:
        return None
    (b0, b1), holes = m["betti"], int(m["floor_holes"])
    head = f"Rips complex b0 = {b0}, b1 = {b1}, floor holes {holes}"
    if not m["complete"]:
        return f"{head} (the fence is not empty: no certificate)"
    if b0 == 1 and b1 == holes:
        if _covered(m) >= min_coverage:
            return f"{head}: no coverage hole"
        return (
            f"{head}, but the fence closed on sides no wall bounds "
            f"({100 * _covered(m):.1f} % covered): the certificate does not apply"
        )
    why = []
    if b0 != 1:
        why.append(f"the network is in {b0} pieces" if b0 > 1 else "no robots")
    if b1 > holes:
        extra = b1 - holes
        why.append(
            f"{_plural(extra, 'possible coverage hole')} (cycles of the complex no triangles fill; "
            f"{100 * _covered(m):.1f} % measured covered)"
        )
    elif b1 < holes:
        why.append(f"{_plural(holes - b1, 'obstacle')} inside triangles or out of the network")
    return f"{head}: " + ", ".join(why)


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
    name: str,
    m: Mapping[str, Any],
    video: str | None = None,
    dispatch: Mapping[str, Any] | None = None,
    why_not: str | None = None,
    min_coverage: float = DEFAULT_MIN_COVERAGE,
) -> str:
    """`<name>: <verdict>; robots ...; coverage ...; certificate; cycles, physics steps, wall time;
    events[; video]`.

    The verdict is the algorithm's own (its fence is empty, or why it stopped), with what ground
    truth adds to it; the figures after it are ground truth, so a disagreement shows on the line.
    """
    parts = [
        f"{name}: {verdict(m)}",
        f"robots {m['robots']} (area bound {m['bound_area']}, ratio {m['ratio']:.3f})",
        f"coverage {m['coverage_fraction']:.4f}"
        + (f" ({m['coverage_reachable']:.4f} of the reachable)" if m.get("unreachable_area") else ""),
    ]
    cert = certificate_clause(m, min_coverage)
    if cert:
        parts.append(cert)
    parts.append(f"{m['steps']} cycles, {m['physics_steps']} physics steps, {m['wall_time_s']:.2f} s")
    parts += [_event_clause(e) for e in (dispatch or {}).get("events", [])]
    stopped = (dispatch or {}).get("stopped")
    if stopped:
        parts.append(f"dispatch {stopped}")
    if video:
        parts.append(f"video {video}")
    if why_not and why_not != m["incomplete_reason"]:
        parts.append(f"goal not reached: {why_not}")
    return "; ".join(parts)
