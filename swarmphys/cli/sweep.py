"""`swarmphys sweep`: the command-line face of :func:`swarmphys.sweep`.

Exit status: 0 every run of the grid has its row and none failed, 1 some runs are error rows,
2 bad input (a bad range or value, an unknown parameter, an unusable --out), 130 interrupted
(every finished row is kept; --resume continues).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from swarmphys.cli.subcommand import BadInput, Subcommand
from swarmphys.extras import require
from swarmphys.scenario import DEFAULT_SCENARIO
from swarmphys.sweeps.cluster import ClusterError
from swarmphys.sweeps.grid import GridError, parse_set

__all__ = ["DEFAULT_RADIUS", "DEFAULT_VISIBILITY", "SWEEP"]

# The grid of `swarmphys sweep` without a scenario: the default room, 50 runs of 0.05-1 s each.
DEFAULT_RADIUS = "0.1:0.5:5"
DEFAULT_VISIBILITY = "1.5:6:10"


def _arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "scenario",
        nargs="?",
        help=f"a scenario .toml file or a bundled name (default: {DEFAULT_SCENARIO} over a small grid: "
        f"--radius {DEFAULT_RADIUS} --visibility {DEFAULT_VISIBILITY})",
    )
    p.add_argument("--radius", help="robot radii: start:stop:count or a comma list")
    p.add_argument("--visibility", help="visibilities r_v: start:stop:count or a comma list")
    p.add_argument("--seeds", default="1", help="a count N (seeds 1..N) or a comma list (default 1)")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUES",
        help="sweep any other scenario parameter too, e.g. coverage.rules=thesis,swarmphys (repeatable)",
    )
    p.add_argument("--out", help="output folder (default: sweep-<scenario name>)")
    p.add_argument("--workers", type=int, help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786")
    p.add_argument(
        "--resume", action="store_true", help="continue the sweep in --out: run only what is missing"
    )
    p.add_argument("--run-timeout", type=float, help="seconds a run may take; later it is an error row")
    p.add_argument("--video-every", type=int, metavar="K", help="a GIF (in DIR/videos/) of every K-th cell")
    p.add_argument("--no-plots", action="store_true", help="write no PNG plots")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary")


def _handler(a: argparse.Namespace) -> int:
    require("sweep", "swarmphys sweep")
    from swarmphys.sweeps.runner import SweepError, sweep  # lazy: pandas and Dask load only here

    default = a.scenario is None
    try:
        df = sweep(
            a.scenario or DEFAULT_SCENARIO,
            out=a.out,
            radius=a.radius or (DEFAULT_RADIUS if default else None),
            visibility=a.visibility or (DEFAULT_VISIBILITY if default else None),
            seeds=a.seeds,
            params=parse_set(a.set),
            workers=a.workers,
            scheduler=a.scheduler,
            resume=a.resume,
            run_timeout=a.run_timeout,
            video_every=a.video_every,
            plots=not a.no_plots,
            progress=not a.quiet,
        )
    except (GridError, SweepError, ClusterError) as exc:
        raise BadInput(str(exc)) from None
    errors = int((df["error"] != "").sum())
    if not a.quiet:
        ok = df[df["error"] == ""]
        cov = ok["coverage_fraction"]
        where = str(Path(df.attrs["plots"][0]).parent) if df.attrs["plots"] else "(none)"
        print(
            f"sweep: {len(df)} runs in the table ({df.attrs['ran']} ran now, {df.attrs['kept']} kept); "
            f"{errors} errors; {int(ok['complete'].sum())} complete; coverage "
            f"{cov.min():.4f}-{cov.max():.4f}; plots in {where}"
            if len(ok)
            else f"sweep: {len(df)} runs in the table, all errors",
            file=sys.stderr,
        )
    return 1 if errors else 0


SWEEP = Subcommand("sweep", "run a scenario over a grid of parameters on Dask", _arguments, _handler)
