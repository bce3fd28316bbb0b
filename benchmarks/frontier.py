"""The forgetting factor at work (8.1.4): how many robots take part in the computation each
cycle, with the frontier-only fence test and its periodic whole-graph check, against the whole
graph (every robot, what a computation without exceptions over the network would involve).
Prints a Markdown table and writes benchmarks/frontier.png.

    .venv/bin/python benchmarks/frontier.py [--scenario hall-100x60] [--p-failure 0.05]
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

from _common import pool_map, scenario, table

from swarmphys import run_coverage


def one(job: tuple[str, str, dict]) -> tuple[str, dict, list[int]]:
    name, label, extra = job
    robots: list[int] = []
    m = run_coverage(scenario(name, **extra), progress=lambda n, _: robots.append(n)).metrics
    return label, m, robots


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenario", default="hall-100x60")
    ap.add_argument("--p-failure", type=float, default=0.05)
    ap.add_argument("--full-check-every", type=int, default=25)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--plot", default=str(Path(__file__).with_name("frontier.png")))
    a = ap.parse_args()
    fail = {"p_failure": a.p_failure, "full_check_every": a.full_check_every}
    runs = [
        ("no failures, frontier only", {}),
        (f"p_failure {a.p_failure:g}, frontier only", fail),
        (f"p_failure {a.p_failure:g}, every edge tested", {**fail, "frontier_only": False}),
    ]
    print(f"[frontier] {len(runs)} runs of {a.scenario}", file=sys.stderr)
    out = pool_map(one, [(a.scenario, label, extra) for label, extra in runs], a.jobs)
    rows = []
    for label, m, robots in out:
        c = m["computing_per_cycle"]
        rows.append(
            (
                label,
                m["robots"],
                m["failed"],
                m["steps"],
                f"{statistics.mean(c):.1f}",
                f"{statistics.median(c):.0f}",
                max(c),
                m["full_checks"],
                f"{statistics.mean(robots):.1f}",
                f"{m['coverage_fraction']:.4f}",
                "yes" if m["complete"] else "NO",
            )
        )
    header = ["run", "robots", "failed", "cycles", "computing mean", "median", "max", "whole-graph checks"]
    print(table([*header, "whole graph (mean robots)", "coverage", "complete"], rows))
    _plot(out, a.plot, a.scenario)


def _plot(out: list[tuple[str, dict, list[int]]], path: str, name: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 4.5))
    for (label, m, _), colour in zip(out, ("tab:blue", "tab:orange", "tab:green"), strict=True):
        ax.plot(m["computing_per_cycle"], lw=0.8, c=colour, label=f"computing: {label}")
    robots = out[1][2]
    ax.plot(robots, "k--", lw=1, label="every robot (whole graph)")
    ax.set_yscale("symlog", linthresh=1.0)  # cycles with a rejected drive compute nothing: 0
    ax.set_xlabel("cycle")
    ax.set_ylabel("robots taking part in the computation")
    ax.set_title(f"{name}: frontier-only fence tests, whole-graph check every 25 cycles when needed")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    print(f"[frontier] plot: {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
