"""Plots of a sweep (matplotlib, PNG): heatmaps over radius x visibility, robots against r_v.

Heatmaps average the runs of a cell over its seeds; a cell whose runs all failed is grey and
marked "err". Swept parameters other than radius and visibility become facets (one panel per
combination of their values). The robots plot draws, like the thesis's Fig. 8.9, the robots at the
end against r_v beside the chapter 5 bounds: N_MC of eq. 5.2 for a rectangular floor and the area
bound floor(2A / (sqrt(3) r_v^2)) for any floor.
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from swarmphys.analysis import metrics
from swarmphys.scenario.spec import Scenario
from swarmphys.sweeps.grid import Grid, Value

__all__ = [
    "HEATMAPS",
    "Heatmap",
    "cell_edges",
    "cell_means",
    "facets",
    "heatmap_figure",
    "plot_sweep",
    "robots_figure",
]


@dataclass(frozen=True)
class Heatmap:
    """One heatmap file: the column it averages and how it is drawn."""

    stem: str  # file name without .png
    column: str
    title: str
    cmap: str
    fmt: str  # cell annotation
    lo: float | None = None  # colour range; None: the data's
    hi: float | None = None


HEATMAPS = (
    Heatmap(
        "heatmap_coverage", "coverage_fraction", "coverage fraction (ground truth)", "viridis", ".4f", hi=1.0
    ),
    Heatmap(
        "heatmap_complete",
        "complete",
        "share of runs complete (the algorithm's verdict)",
        "RdYlGn",
        ".2g",
        0,
        1,
    ),
    Heatmap("heatmap_ratio", "ratio", "robots / area bound", "magma_r", ".3g"),
)
Overlay = Callable[[Any], None]  # draws on a heatmap's axes (in radius, visibility coordinates)


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def facets(grid: Grid) -> list[tuple[tuple[str, Value], ...]]:
    """Every combination of the values of the swept parameters other than radius and visibility."""
    others = [(p.name, vals) for p, vals in grid.params if p.name not in ("radius", "visibility")]
    return [
        tuple(zip([n for n, _ in others], combo, strict=True))
        for combo in itertools.product(*(v for _, v in others))
    ]


def _select(df: pd.DataFrame, facet: Sequence[tuple[str, Value]]) -> pd.DataFrame:
    mask = np.ones(len(df), dtype=bool)
    for name, value in facet:
        mask &= (df[name] == value).to_numpy()
    return df[mask]


def cell_means(df: pd.DataFrame, column: str) -> pd.DataFrame:
    """Per (radius, visibility): the mean of column over runs without error, and the runs that failed."""
    ok = (df["error"] == "").to_numpy()
    vals = np.where(ok, df[column].astype("Float64").to_numpy(dtype=float, na_value=np.nan), np.nan)
    g = pd.DataFrame({"radius": df["radius"], "visibility": df["visibility"], "v": vals, "err": ~ok})
    return g.groupby(["radius", "visibility"], sort=True).agg(mean=("v", "mean"), errors=("err", "sum"))


def cell_edges(values: np.ndarray) -> np.ndarray:
    """Cell edges around sorted centres: midpoints inside, half a gap beyond the ends."""
    if len(values) == 1:
        half = 0.1 * abs(values[0]) or 0.5
        return np.array([values[0] - half, values[0] + half])
    mid = (values[1:] + values[:-1]) / 2
    return np.concatenate([[2 * values[0] - mid[0]], mid, [2 * values[-1] - mid[-1]]])


def _title(facet: Sequence[tuple[str, Value]]) -> str:
    return ", ".join(f"{n}={v}" for n, v in facet)


def _panels(plt: Any, n: int, size: tuple[float, float]) -> tuple[Any, list[Any]]:
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(
        rows, cols, figsize=(size[0] * cols, size[1] * rows), squeeze=False, layout="constrained"
    )
    flat = list(axes.ravel())
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def _range(means: Sequence[pd.DataFrame], spec: Heatmap) -> tuple[float, float]:
    """The colour range: fixed ends from the spec, the data's range for the others (coverage
    reaches down to at least 0.9 so that 0.9999 and 1 do not look like opposites)."""
    pool = np.concatenate([m["mean"].to_numpy(dtype=float) for m in means]) if means else np.array([])
    pool = pool[np.isfinite(pool)]
    lo = spec.lo if spec.lo is not None else (float(pool.min()) if pool.size else 0.0)
    hi = spec.hi if spec.hi is not None else (float(pool.max()) if pool.size else 1.0)
    if spec.column == "coverage_fraction":
        lo = min(lo, 0.9)
    return (lo, hi) if hi > lo else (lo - 0.5, hi + 0.5)


def heatmap_figure(
    df: pd.DataFrame, grid: Grid, spec: Heatmap, overlay: Overlay | None = None, scenario_name: str = ""
) -> Any:
    """A figure with one radius x visibility heatmap of spec.column per facet."""
    plt = _pyplot()
    values = dict((p.name, vals) for p, vals in grid.params)
    xs = np.array(sorted(values["radius"]), dtype=float)
    ys = np.array(sorted(values["visibility"]), dtype=float)
    panels = facets(grid)
    means = [cell_means(_select(df, f), spec.column) for f in panels]
    lo, hi = _range(means, spec)
    fig, axes = _panels(plt, len(panels), (5.2, 4.2))
    colour = plt.get_cmap(spec.cmap).with_extremes(bad="#bbbbbb")
    mesh = None
    annotate = len(xs) * len(ys) <= 144
    for ax, facet, m in zip(axes, panels, means, strict=True):
        z = np.full((len(ys), len(xs)), np.nan)
        for key, row in m.iterrows():
            r, v = float(key[0]), float(key[1])  # type: ignore[index]  # a (radius, visibility) index
            mean, errors = float(row["mean"]), int(row["errors"])
            z[int(np.searchsorted(ys, v)), int(np.searchsorted(xs, r))] = mean
            if not annotate:
                continue
            text = format(mean, spec.fmt) if np.isfinite(mean) else "err"
            if errors and np.isfinite(mean):
                text += f"\n{errors} err"
            rgb = colour((mean - lo) / (hi - lo)) if np.isfinite(mean) else (0.73, 0.73, 0.73)
            dark = 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2] < 0.5
            ax.text(r, v, text, ha="center", va="center", fontsize=7, color="white" if dark else "black")
        mesh = ax.pcolormesh(
            cell_edges(xs), cell_edges(ys), np.ma.masked_invalid(z), cmap=colour, vmin=lo, vmax=hi
        )
        ax.set_xticks(xs, [f"{x:g}" for x in xs], rotation=45 if len(xs) > 6 else 0)
        ax.set_yticks(ys, [f"{y:g}" for y in ys])
        ax.set_xlabel("robot radius R")
        ax.set_ylabel("visibility r_v")
        ax.set_title(_title(facet) or scenario_name, fontsize=9)
        if overlay is not None:
            overlay(ax)
            ax.set_xlim(*cell_edges(xs)[[0, -1]])
            ax.set_ylim(*cell_edges(ys)[[0, -1]])
    fig.suptitle(f"{scenario_name}: {spec.title}" if scenario_name else spec.title)
    if mesh is not None:
        fig.colorbar(mesh, ax=axes, shrink=0.85)
    return fig


def robots_figure(df: pd.DataFrame, grid: Grid, scn: Scenario) -> Any:
    """Robots at the end against r_v (one line per radius, min-max over seeds), with the bounds."""
    plt = _pyplot()
    panels = facets(grid)
    fig, axes = _panels(plt, len(panels), (5.6, 4.2))
    ok = df[df["error"] == ""]
    vis = sorted(float(v) for v in dict((p.name, v) for p, v in grid.params)["visibility"])
    lo, hi = (vis[0] * 0.9, vis[-1] * 1.1) if len(vis) == 1 else (vis[0], vis[-1])
    rv = np.linspace(lo, hi, 400)
    area = metrics.free_space(scn).area
    dims = metrics.rectangle_dims(scn)
    colours = plt.get_cmap("viridis")
    radii = sorted(dict((p.name, v) for p, v in grid.params)["radius"])
    for ax, facet in zip(axes, panels, strict=True):
        sel = _select(ok, facet)
        for k, r in enumerate(radii):
            g = sel[sel["radius"] == r].groupby("visibility")["robots"]
            if not len(g):
                continue
            stats = g.agg(["mean", "min", "max"]).astype(float)
            x = stats.index.to_numpy(dtype=float)
            err = [stats["mean"] - stats["min"], stats["max"] - stats["mean"]]
            c = colours(k / max(1, len(radii) - 1))
            ax.errorbar(x, stats["mean"], yerr=err, marker="o", ms=4, capsize=3, color=c, label=f"R = {r:g}")
        if dims is not None:
            ax.plot(rv, [metrics.n_mc_rect(*dims, r) for r in rv], "k-", lw=1.2, label="N_MC (eq. 5.2)")
        ax.plot(rv, [metrics.area_bound(area, r) for r in rv], "k--", lw=1.0, label="area bound 2A/(√3 r_v²)")
        ax.set_xlabel("visibility r_v")
        ax.set_ylabel("robots at the end")
        ax.set_yscale("log")
        ax.set_title(_title(facet) or scn.name, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"{scn.name}: robots against r_v and the chapter 5 bounds")
    return fig


def _save(fig: Any, path: Path) -> Path:
    """Save a figure as PNG through a temporary file renamed into place."""
    plt = _pyplot()
    tmp = path.with_name(path.name + ".part")
    try:
        fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if tmp.exists():
            tmp.unlink()
    return path


def plot_sweep(df: pd.DataFrame, grid: Grid, scn: Scenario, out: str | os.PathLike[str]) -> list[Path]:
    """Write the heatmaps and the robots plot of a sweep into out; returns the files written."""
    folder = Path(out)
    written = []
    for spec in HEATMAPS:
        fig = heatmap_figure(df, grid, spec, scenario_name=scn.name)
        written.append(_save(fig, folder / f"{spec.stem}.png"))
    written.append(_save(robots_figure(df, grid, scn), folder / "robots_vs_rv.png"))
    return written
