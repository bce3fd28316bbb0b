"""The one-line human summary of a finished run that `swarmphys run` prints (stderr)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["summary_line"]


def summary_line(name: str, m: Mapping[str, Any], video: str | None = None) -> str:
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
    if video:
        parts.append(f"video {video}")
    return "; ".join(parts)
