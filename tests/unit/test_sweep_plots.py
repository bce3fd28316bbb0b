"""The sweep's plots: the numbers a heatmap draws are the per-cell means over seeds, by hand."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import QuadMesh

from swarmphys import load_scenario
from swarmphys.sweeps.grid import build_grid
from swarmphys.sweeps.plots import HEATMAPS, cell_edges, cell_means, facets, heatmap_figure, robots_figure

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
