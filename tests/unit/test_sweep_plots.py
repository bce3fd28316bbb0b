"""The sweep's plots: the numbers a heatmap draws are the per-cell means over seeds, by hand."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pandas as pd
import pytest
from matplotlib.axes import Axes
from matplotlib.collections import QuadMesh
from matplotlib.colors import to_hex
from matplotlib.figure import Figure

from swarmphys import load_scenario
from swarmphys.sweeps.grid import build_grid
from swarmphys.sweeps.plots import (
    HEATMAPS,
    Heatmap,
    cell_edges,
    cell_means,
    facets,
    heatmap_figure,
    robots_figure,
)

SCN = load_scenario("rect-25x20")
GRID = build_grid(
    SCN, radius="0.1,0.2", visibility="3,5", params={"coverage.rules": "thesis,swarmphys"}, seeds=2
)


def _frame() -> pd.DataFrame:
    rows = []
    for c in GRID.cells():
        v = dict(c.values)
        # by hand: coverage = 0.9 + radius + visibility/100 + seed/1000; rules=thesis at (0.2, 3) fails
        failed = v["coverage.rules"] == "thesis" and v["radius"] == 0.2 and v["visibility"] == 3.0
        cov = 0.9 + v["radius"] / 10 + v["visibility"] / 100 + c.seed / 1000
        rows.append(
            {**v, "seed": c.seed, "coverage_fraction": math.nan if failed else cov, "robots": 10 * c.seed,
             "ratio": 1.0, "complete": not failed and c.seed == 1, "error": "boom" if failed else "",
             "run_id": c.run_id}
        )  # fmt: skip
    df = pd.DataFrame(rows)
    df["complete"] = df["complete"].astype("boolean")
    return df


def test_facets_are_the_other_parameters() -> None:
    assert facets(GRID) == [(("coverage.rules", "thesis"),), (("coverage.rules", "swarmphys"),)]


def test_cell_means_average_seeds_and_skip_failed_runs() -> None:
    df = _frame()
    m = cell_means(df[df["coverage.rules"] == "swarmphys"], "coverage_fraction")
    # seeds 1 and 2 average to seed 1.5: 0.9 + 0.01 + 0.03 + 0.0015 at (0.1, 3)
    assert abs(m.loc[(0.1, 3.0), "mean"] - 0.9415) < 1e-12
    thesis = cell_means(df[df["coverage.rules"] == "thesis"], "coverage_fraction")
    assert np.isnan(thesis.loc[(0.2, 3.0), "mean"]) and thesis.loc[(0.2, 3.0), "errors"] == 2
    share = cell_means(df[df["coverage.rules"] == "swarmphys"], "complete")
    assert (share["mean"] == 0.5).all()  # seed 1 complete, seed 2 not


@pytest.mark.slow
def test_heatmap_draws_the_means_in_radius_visibility_order() -> None:
    spec = next(h for h in HEATMAPS if h.column == "coverage_fraction")
    fig = heatmap_figure(_frame(), GRID, spec)
    panels = [ax for ax in fig.axes if ax.get_title()]  # the colour bar has no title
    meshes = [c for ax in panels for c in ax.collections if isinstance(c, QuadMesh)]
    assert len(meshes) == 2
    thesis = np.ma.filled(meshes[0].get_array(), np.nan).reshape(2, 2)  # rows: visibility 3, 5
    expected = np.array([[0.9415, np.nan], [0.9615, 0.9715]])
    assert np.allclose(thesis, expected, equal_nan=True)
    assert np.allclose(cell_edges(np.array([0.1, 0.2])), [0.05, 0.15, 0.25])
    fig.clf()


def test_robots_plot_has_the_bounds_of_the_room() -> None:
    fig = robots_figure(_frame(), GRID, SCN)
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    n_mc = lines["N_MC (eq. 5.2)"]
    x, y = n_mc.get_xdata(), n_mc.get_ydata()
    # eq. 5.2 for 25 x 20 at r = 5 is 21 (thesis 8.2.1); the area bound floor(1000 / (sqrt(3) 25)) = 23
    assert y[np.argmin(abs(np.asarray(x) - 5.0))] == 21
    area = lines["area bound 2A/(√3 r_v²)"]
    assert area.get_ydata()[np.argmin(abs(np.asarray(area.get_xdata()) - 5.0))] == 23
    fig.clf()


SMALL = build_grid(SCN, radius="0.1,0.2", visibility="3,5", seeds=1)  # one panel, 2 x 2 cells
LOW, HIGH = (0.1, 3.0), (0.2, 5.0)  # (radius, visibility) of the worst and the best cell


def _small_frame() -> pd.DataFrame:
    """Coverage 0.9 (the bottom of its colour range) at LOW, 1.0 (the top) at HIGH, 0.95 elsewhere;
    every run complete except at LOW."""
    rows = []
    for c in SMALL.cells():
        v = dict(c.values)
        at = (v["radius"], v["visibility"])
        cov = 0.9 if at == LOW else 1.0 if at == HIGH else 0.95
        rows.append(
            {**v, "seed": c.seed, "coverage_fraction": cov, "complete": at != LOW, "ratio": 1.0, "error": "",
             "run_id": c.run_id}
        )  # fmt: skip
    df = pd.DataFrame(rows)
    df["complete"] = df["complete"].astype("boolean")
    return df


def _spec(column: str) -> Heatmap:
    return next(h for h in HEATMAPS if h.column == column)


def _small_heatmap(column: str, overlay: Callable[[Axes], None] | None = None) -> tuple[Figure, Axes]:
    """The heatmap of column over the small frame, and its one panel (the colour bar has no title)."""
    fig = heatmap_figure(_small_frame(), SMALL, _spec(column), overlay=overlay, scenario_name=SCN.name)
    (panel,) = [ax for ax in fig.axes if ax.get_title()]
    return fig, panel


def _mesh(ax: Axes) -> QuadMesh:
    (mesh,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
    return mesh


def test_annotations_are_white_on_dark_cells_and_black_on_light_ones() -> None:
    """Catches a wrong luminance sum choosing the text colour: on viridis the best cell (yellow)
    needs black text and the worst (dark purple) white, or the numbers cannot be read."""
    fig, ax = _small_heatmap("coverage_fraction")
    colours = {t.get_position(): to_hex(t.get_color()) for t in ax.texts}
    # viridis(1) = (0.99, 0.91, 0.14): luminance 0.299 0.99 + 0.587 0.91 + 0.114 0.14 = 0.85
    assert colours[HIGH] == "#000000"
    # viridis(0) = (0.27, 0.00, 0.33): luminance 0.12
    assert colours[LOW] == "#ffffff"
    fig.clf()


def test_the_share_of_runs_complete_is_drawn_on_a_fixed_0_to_1_scale() -> None:
    """Catches the top of the "complete" colour scale moved off 1: a cell where every run
    completed must get the top colour (full green), one where none did the bottom."""
    fig, ax = _small_heatmap("complete")
    mesh = _mesh(ax)
    assert mesh.norm(1.0) == 1.0 and mesh.norm(0.0) == 0.0
    assert mesh.get_clim() == (0.0, 1.0)
    fig.clf()


def test_panels_are_wider_than_tall() -> None:
    """Catches the figure width taken from the panel height: panels are landscape, room for the
    colour bar and the axis labels beside the cells."""
    for fig, cols in (
        (_small_heatmap("coverage_fraction")[0], 1),
        (heatmap_figure(_frame(), GRID, _spec("coverage_fraction")), 2),
        (robots_figure(_frame(), GRID, SCN), 2),
    ):
        width, height = fig.get_size_inches()
        assert width / cols > height  # one row of panels
        fig.clf()


def test_an_overlay_does_not_change_the_cells_shown() -> None:
    """Catches the axes cut after an overlay is drawn: whatever the overlay draws, the axes
    still show every cell, from the first edge to the last."""

    def overlay(ax: Axes) -> None:
        ax.plot([0.0, 10.0], [0.0, 100.0])  # far outside the cells

    fig, ax = _small_heatmap("coverage_fraction", overlay)
    # cells around radius 0.1, 0.2 and visibility 3, 5: edges 0.05..0.25 and 2..6
    assert ax.get_xlim() == pytest.approx((0.05, 0.25))
    assert ax.get_ylim() == pytest.approx((2.0, 6.0))
    fig.clf()
