"""Robustness of coverage to robot failures, placement noise and bearing noise (8.2):
the 25 x 20 room of Fig. 8.7 (r_v = 5, phi = 0.5), one factor at a time, 5 seeds each, both rule
sets. Prints a Markdown table and writes benchmarks/robustness.png.

    .venv/bin/python benchmarks/robustness.py [--seeds 5] [--jobs 2] [--scenario rect-25x20]
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from pathlib import Path

from _common import metrics, pool_map, scenario, table

FACTORS = {
    "p_failure": [0.0, 0.05, 0.1, 1 / 3],
    "placement_noise / r_v": [0.0, 0.01, 0.05, 0.1],
    "bearing_noise (deg)": [0.0, 1.0, 3.0, 5.0],
}
BEYOND = {  # --beyond: where it breaks (runs capped at 300 robots emitted)
    "p_failure": [0.5, 0.67],
    "placement_noise / r_v": [0.2, 0.3],
    "bearing_noise (deg)": [7.0, 8.0, 9.0, 10.0, 15.0, 20.0],
}
BEYOND_MAX_ROBOTS = 300
BEYOND_MAX_CYCLES = 600  # the default room needs 60-170 cycles; a run past 600 has broken down


def _key(factor: str, value: float, r_v: float) -> dict[str, float]:
    if factor == "p_failure":
        return {"p_failure": value}
    if factor.startswith("placement"):
        return {"placement_noise": value * r_v}
    return {"bearing_noise": math.radians(value)}


def one(job: tuple[str, str, str, float, int, int | None]) -> tuple[str, str, float, int, dict]:
    name, rules, factor, value, seed, cap = job
    r_v = scenario(name).robot.visibility
    scn = scenario(name, rules=rules, seed=seed, max_robots=cap, **_key(factor, value, r_v))
    m = metrics(scn, hexagonal=True, max_cycles=BEYOND_MAX_CYCLES if cap else None)
    return rules, factor, value, seed, m


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scenario", default="rect-25x20")
    ap.add_argument("--beyond", action="store_true", help="only the larger values, to see where it breaks")
    ap.add_argument("--plot", default=str(Path(__file__).with_name("robustness.png")))
    a = ap.parse_args()
    factors = BEYOND if a.beyond else FACTORS
    jobs = [
        (a.scenario, rules, factor, value, seed, BEYOND_MAX_ROBOTS if a.beyond else None)
        for rules in ("swarmphys", "thesis")
        for factor, values in factors.items()
        for value in values
        for seed in range(1, a.seeds + 1)
    ]
    print(f"[robustness] {len(jobs)} runs of {a.scenario} on {a.jobs} niced processes", file=sys.stderr)
    groups: dict[tuple[str, str, float], list[dict]] = {}
    for rules, factor, value, _, m in pool_map(one, jobs, a.jobs):
        groups.setdefault((rules, factor, value), []).append(m)
    rows = []
    for (rules, factor, value), ms in groups.items():
        cov = [m["coverage_fraction"] for m in ms]
        rows.append(
            (
                rules,
                factor,
                f"{value:.3g}",
                f"{sum(m['complete'] for m in ms)}/{len(ms)}",
                f"{statistics.mean(cov):.4f}",
                f"{min(cov):.4f}",
                f"{statistics.mean(m['robots'] for m in ms):.1f}",
                f"{statistics.mean(m['failed'] for m in ms):.1f}",
                f"{statistics.mean(m['removed'] for m in ms):.1f}",
                f"{statistics.mean(m['steps'] for m in ms):.1f}",
                f"{statistics.mean(m['hexagonality'] or 0.0 for m in ms):.2f}",
                f"{sum(m['connected'] for m in ms)}/{len(ms)}",
            )
        )
    header = [
        "rules",
        "factor",
        "value",
        "complete",
        "coverage mean",
        "coverage min",
        "robots (alive)",
        "failed",
        "removed",
        "steps",
        "hexagonality",
        "connected",
    ]
    print(table(header, rows))
    if not a.beyond:
        _plot(groups, a.plot)


def _plot(groups: dict[tuple[str, str, float], list[dict]], path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), sharey="row")
    for col, factor in enumerate(FACTORS):
        for rules, colour in (("swarmphys", "tab:blue"), ("thesis", "tab:red")):
            values = FACTORS[factor]
            ms = [groups[(rules, factor, v)] for v in values]
            axes[0, col].plot(
                values, [statistics.mean(m["robots"] for m in g) for g in ms], "o-", c=colour, label=rules
            )
            axes[1, col].plot(
                values, [statistics.mean(m["coverage_fraction"] for m in g) for g in ms], "o-", c=colour
            )
            axes[1, col].plot(
                values, [sum(m["complete"] for m in g) / len(g) for g in ms], "s--", c=colour, alpha=0.5
            )
        axes[1, col].set_xlabel(factor)
    axes[0, 0].set_ylabel("robots at the end (alive)")
    axes[1, 0].set_ylabel("coverage (solid), share complete (dashed)")
    axes[0, 0].legend()
    fig.suptitle("Robustness in the 25 x 20 room (r_v = 5, phi = 0.5), 5 seeds per point")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    print(f"[robustness] plot: {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
