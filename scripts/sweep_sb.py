"""The sweep of the narrow-passage scenario S_B (thesis 9.3) over radius x visibility, both rule sets.

    nice -n 10 .venv/bin/python scripts/sweep_sb.py [--workers 2] [--out out/sb-sweep]

Runs (or resumes) the sweep into --out (results.csv, sweep.json, the state files and the standard
plots; out/ is not kept in git) and draws two pictures into render/: sb-sweep-coverage.png,
ground-truth coverage for each rule set with the thesis's limit r_v + phi = w for each passage
width w of S_B (2, 3, 4, 5), and sb-sweep-rules.png, a map of where each rule set covers the floor.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap

import swarmphys
from swarmphys.sweeps.grid import build_grid
from swarmphys.sweeps.plots import HEATMAPS, cell_edges, cell_means, heatmap_figure

PICTURES = Path(__file__).resolve().parent.parent / "render"
PASSAGES = (2.0, 3.0, 4.0, 5.0)  # widths of S_B's passages (left 3, right 4, up 2, down 5)
RADIUS, VISIBILITY, SEEDS = "0.05:0.55:6", "1.5:6:6", 2
COVERED = 0.99  # a run "covers" the floor when ground truth reaches this


def passage_limits(ax: plt.Axes) -> None:
    """The thesis's 9.3 limit r_v + phi = w (phi = 2R) for each passage, and r_v = 2 phi."""
    r = np.linspace(0.0, 0.7, 50)
    box = {"boxstyle": "round,pad=0.15", "fc": "black", "ec": "none", "alpha": 0.55}
    for w in PASSAGES:
        ax.plot(r, w - 2 * r, color="white", lw=1.3, ls="--")
        ax.text(0.01, w - 0.02, f"r_v+φ = {w:g}", color="white", fontsize=7, va="top", bbox=box)
    ax.plot(r, 4 * r, color="red", lw=1.5, ls=":")
    ax.text(0.27, 1.1, "r_v = 2φ", color="#ff9090", fontsize=7, ha="right", va="bottom", bbox=box)


def comparison(df, grid, out: Path) -> None:
    """Per cell: covered by both rule sets, only by swarmphys, only by thesis, by neither."""
    xs = np.array(sorted(dict((p.name, v) for p, v in grid.params)["radius"]))
    ys = np.array(sorted(dict((p.name, v) for p, v in grid.params)["visibility"]))
    means = {
        rules: cell_means(df[df["coverage.rules"] == rules], "coverage_fraction")["mean"]
        for rules in ("thesis", "swarmphys")
    }
    z = np.full((len(ys), len(xs)), np.nan)
    for (r, v), thesis in means["thesis"].items():
        ours = means["swarmphys"].get((r, v), np.nan)
        if np.isnan(thesis) or np.isnan(ours):
            continue
        z[np.searchsorted(ys, v), np.searchsorted(xs, r)] = 2 * (ours >= COVERED) + (thesis >= COVERED)
    fig, ax = plt.subplots(figsize=(6.4, 5.0), layout="constrained")
    cmap = ListedColormap(["#444444", "#e08214", "#1b7837", "#8ccf7e"]).with_extremes(bad="#bbbbbb")
    mesh = ax.pcolormesh(
        cell_edges(xs), cell_edges(ys), np.ma.masked_invalid(z), cmap=cmap, vmin=-0.5, vmax=3.5
    )
    bar = fig.colorbar(mesh, ax=ax, ticks=[0, 1, 2, 3])
    bar.ax.set_yticklabels(["neither", "thesis only", "swarmphys only", "both"])
    passage_limits(ax)
    ax.set_xlim(*cell_edges(xs)[[0, -1]])
    ax.set_ylim(*cell_edges(ys)[[0, -1]])
    ax.set_xticks(xs, [f"{x:g}" for x in xs])
    ax.set_yticks(ys, [f"{y:g}" for y in ys])
    ax.set_xlabel("robot radius R")
    ax.set_ylabel("visibility r_v")
    ax.set_title(f"sb: which rules reach coverage >= {COVERED} (mean of {SEEDS} seeds)", fontsize=10)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="out/sb-sweep", help="the sweep's folder (resumed when it exists)")
    a = ap.parse_args()
    folder = Path(a.out)
    rules = {"coverage.rules": "thesis,swarmphys"}
    df = swarmphys.sweep(
        "sb", out=folder, radius=RADIUS, visibility=VISIBILITY, seeds=SEEDS, params=rules,
        workers=a.workers, resume=True, run_timeout=600,
    )  # fmt: skip
    scn = swarmphys.load_scenario("sb")
    grid = build_grid(scn, radius=RADIUS, visibility=VISIBILITY, seeds=SEEDS, params=rules)
    spec = next(h for h in HEATMAPS if h.column == "coverage_fraction")
    fig = heatmap_figure(df, grid, spec, overlay=passage_limits, scenario_name="sb")
    fig.savefig(PICTURES / "sb-sweep-coverage.png", dpi=110)
    plt.close(fig)
    comparison(df, grid, PICTURES / "sb-sweep-rules.png")
    print(f"{len(df)} runs, {int((df['error'] != '').sum())} errors; wrote render/sb-sweep-*.png")


if __name__ == "__main__":
    main()
