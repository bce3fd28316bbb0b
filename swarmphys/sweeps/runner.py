"""`swarmphys.sweep(...)`: run a grid of coverage runs on Dask and keep a table that survives a crash.

The driver (this process) is the only writer in DIR: it submits every missing run to the cluster,
and as each one finishes it writes the run's state file to DIR/runs/, its GIF (when asked) to
DIR/videos/, and then appends its row to DIR/results.csv. A run whose row is in the table is
finished; `resume=True` runs exactly the others. At the end it draws the plots (DIR/*.png).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import sys
import tempfile
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from swarmphys.scenario import DEFAULT_SCENARIO, Scenario, load_scenario
from swarmphys.state import write_atomic
from swarmphys.sweeps.cluster import connect, total_threads
from swarmphys.sweeps.grid import Cell, Grid, build_grid
from swarmphys.sweeps.table import ResultsTable, finished_runs, read_results
from swarmphys.sweeps.task import RunOutput, RunSpec, run_spec

if TYPE_CHECKING:  # pragma: no cover
    from distributed import Client, Future

__all__ = ["MANIFEST", "RESULTS", "SweepError", "sweep"]

RESULTS = "results.csv"
MANIFEST = "sweep.json"
_FORMAT = "swarmphys-sweep/1"


class SweepError(ValueError):
    """Bad sweep input that is not a scenario error: an output folder that cannot be used, a
    --resume of a different sweep, a bad option value. One line; the CLI exits 2."""


@dataclass(frozen=True)
class Plan:
    """A checked sweep before it runs: scenario, grid, folder, and how each run is made."""

    scenario: Scenario
    grid: Grid
    out: Path
    resume: bool
    run_timeout: float | None
    video_every: int | None
    video_steps: int | None

    def specs(self, cells: Sequence[Cell]) -> list[RunSpec]:
        params = dict(self.grid.params)
        by_name = {p.name: p for p in params}
        first_seed = self.grid.seeds[0]
        return [
            RunSpec(
                self.scenario,
                tuple((by_name[n], v) for n, v in c.values),
                c.seed,
                c.run_id,
                self.run_timeout,
                video=self.video_every is not None
                and c.cell_index % self.video_every == 0
                and c.seed == first_seed,
                video_every=self.video_steps,
            )
            for c in cells
        ]


# --------------------------------------------------------------------------- checks


def _canonical(value: Any) -> Any:
    """A scenario as plain data, leaving out every field at its default: a key added to the
    scenario dataclasses later (with a default) does not change the fingerprint of a sweep."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out = {}
        for f in dataclasses.fields(value):
            v = getattr(value, f.name)
            if f.default is not dataclasses.MISSING and v == f.default:
                continue
            if f.default_factory is not dataclasses.MISSING and v == f.default_factory():
                continue
            c = _canonical(v)
            if c != {} or not dataclasses.is_dataclass(v):  # a table all at its defaults adds nothing
                out[f.name] = c
        return out
    if isinstance(value, (tuple, list)):
        return [_canonical(v) for v in value]
    return value


def _fingerprint(scn: Scenario) -> str:
    """A hash of everything that defines the scenario's runs (not where it was read from)."""
    data = _canonical(dataclasses.replace(scn, source=""))
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


def _manifest(plan: Plan) -> dict[str, Any]:
    return {
        "format": _FORMAT,
        "scenario": plan.scenario.name,
        "scenario_source": plan.scenario.source,
        "scenario_fingerprint": _fingerprint(plan.scenario),
        **plan.grid.describe(),
    }


def _usable_folder(out: Path) -> None:
    """Create DIR (and its parents) and prove a file can be written in it."""
    if out.exists() and not out.is_dir():
        raise SweepError(f"--out: {out}: is a file, not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".write-test-", dir=out)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise SweepError(f"--out: {out}: cannot write there ({exc.strerror or exc})") from None


def _check_resume(plan: Plan) -> None:
    """Without resume DIR must hold no sweep; with it, DIR's sweep must be this one."""
    results, manifest = plan.out / RESULTS, plan.out / MANIFEST
    if not plan.resume:
        if results.exists() or manifest.exists():
            raise SweepError(
                f"--out: {plan.out} already holds a sweep ({RESULTS}): pass --resume to continue it, "
                "or choose another folder"
            )
        return
    if not manifest.exists():
        if results.exists():
            raise SweepError(f"--resume: {plan.out}: {RESULTS} has no {MANIFEST} beside it")
        return
    try:
        old = json.loads(manifest.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise SweepError(f"--resume: {manifest}: unreadable ({exc})") from None
    new = _manifest(plan)
    for key in ("format", "scenario", "scenario_fingerprint", "parameters", "seeds"):
        if old.get(key) != new[key]:
            shown = "the scenario's contents" if key == "scenario_fingerprint" else key
            raise SweepError(
                f"--resume: {plan.out} holds a different sweep ({shown}: {old.get(key)!r} there, "
                f"{new[key]!r} here); use the same scenario and grid, or another folder"
            )


def plan_sweep(
    scenario: str | os.PathLike[str] | Scenario = DEFAULT_SCENARIO,
    *,
    out: str | os.PathLike[str] | None = None,
    radius: str | Sequence[float] | None = None,
    visibility: str | Sequence[float] | None = None,
    seeds: int | str | Sequence[int] = 1,
    params: Mapping[str, str | Sequence[Any]] | None = None,
    resume: bool = False,
    run_timeout: float | None = None,
    video_every: int | None = None,
    video_steps: int | None = None,
) -> Plan:
    """Check everything about a sweep before anything runs (raises ScenarioError, GridError or
    SweepError with one line), and prepare DIR."""
    scn = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    grid = build_grid(scn, radius=radius, visibility=visibility, params=params, seeds=seeds)
    if run_timeout is not None and not run_timeout > 0:
        raise SweepError(f"--run-timeout: must be a positive number of seconds, got {run_timeout:g}")
    if video_every is not None and video_every < 1:
        raise SweepError(f"--video-every: must be at least 1, got {video_every}")
    folder = Path(out) if out is not None else Path(f"sweep-{scn.name}")
    plan = Plan(scn, grid, folder, resume, run_timeout, video_every, video_steps)
    _usable_folder(folder)
    _check_resume(plan)
    return plan


# --------------------------------------------------------------------------- running


class _Bar:
    """The progress bar over runs: done, failed, running, time left (tqdm on stderr)."""

    def __init__(self, total: int, done: int, enabled: bool) -> None:
        from tqdm import tqdm

        self.failed = 0
        self.bar = tqdm(
            total=total,
            initial=done,
            desc="sweep",
            unit=" runs",
            file=sys.stderr,
            dynamic_ncols=True,
            disable=not enabled,
            smoothing=0.1,
        )

    def update(self, failed: bool, running: int) -> None:
        self.failed += failed
        self.bar.set_postfix_str(f"failed {self.failed}, running {running}", refresh=False)
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


def _write_outputs(out: Path, output: RunOutput) -> None:
    """State file and GIF first, the row last: a row in the table means its files are there."""
    rid = output.row["run_id"]
    if output.state_json is not None:
        write_atomic(out / "runs" / f"{rid}.json", output.state_json)
    if output.gif is not None:
        output.row["video"] = f"videos/{rid}.gif"
        target = out / "videos" / f"{rid}.gif"
        target.parent.mkdir(exist_ok=True)
        tmp = target.with_name(target.name + ".part")
        tmp.write_bytes(output.gif)
        os.replace(tmp, target)


def _failed_task(spec: RunSpec, exc: BaseException) -> RunOutput:
    """The row of a run whose task itself failed (a worker that died, a result that would not load)."""
    row: dict[str, Any] = {p.name: v for p, v in spec.overrides}
    row.update(seed=spec.seed, run_id=spec.run_id, error=f"{type(exc).__name__}: {exc}")
    return RunOutput(row)


def _run_on(
    client: Client,
    specs: Sequence[RunSpec],
    on_done: Callable[[RunOutput], None],
    bar: _Bar,
) -> None:
    """Submit every run, and hand each result to on_done as soon as it arrives."""
    from distributed import as_completed

    tag = os.urandom(4).hex()
    futures: dict[Future, RunSpec] = {
        client.submit(run_spec, s, key=f"swarmphys-run-{s.run_id}-{tag}", pure=False): s for s in specs
    }
    if not client.nthreads():
        bar.bar.write("sweep: the scheduler has no workers yet; the runs wait for the first one")
    threads, checked = total_threads(client), time.monotonic()
    in_flight = len(futures)
    for fut in as_completed(futures):
        spec = futures[fut]
        try:
            output: RunOutput = fut.result()
        except Exception as exc:  # the task failed outside run_spec (a worker died): an error row
            output = _failed_task(spec, exc)
        fut.release()
        on_done(output)
        in_flight -= 1
        if time.monotonic() - checked > 2.0:
            threads, checked = total_threads(client), time.monotonic()
        bar.update(bool(output.row.get("error")), min(threads, in_flight))


def sweep(
    scenario: str | os.PathLike[str] | Scenario = DEFAULT_SCENARIO,
    *,
    out: str | os.PathLike[str] | None = None,
    radius: str | Sequence[float] | None = None,
    visibility: str | Sequence[float] | None = None,
    seeds: int | str | Sequence[int] = 1,
    params: Mapping[str, str | Sequence[Any]] | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    run_timeout: float | None = None,
    video_every: int | None = None,
    video_steps: int | None = None,
    plots: bool = True,
    progress: bool = True,
) -> pd.DataFrame:
    """Run `scenario` over radius x visibility x params x seeds on Dask; returns the results table.

    Ranges are "start:stop:count" or comma lists (or sequences of values); params maps other
    scenario parameters ("coverage.rules", "coverage.p_failure", ...) to their values; seeds is a
    count (seeds 1..N) or a list. Runs go to a LocalCluster of `workers` processes (default: one
    per core) or to the Dask scheduler at `scheduler`. DIR (`out`, default sweep-<name>) receives
    results.csv, sweep.json, runs/<run_id>.json, videos/ (a GIF of every `video_every`-th cell,
    `video_steps` physics steps a frame, default the video plan's) and the plots. The frame has one row per
    run in grid order; `df.attrs` holds "ran" (runs executed now), "kept" (rows already in DIR)
    and "plots" (paths written).
    """
    if workers is not None and workers < 1:
        raise SweepError(f"--workers: must be at least 1, got {workers}")
    if workers is not None and scheduler is not None:
        raise SweepError("--workers: only for a LocalCluster; a --scheduler's cluster has its own workers")
    plan = plan_sweep(
        scenario,
        out=out,
        radius=radius,
        visibility=visibility,
        seeds=seeds,
        params=params,
        resume=resume,
        run_timeout=run_timeout,
        video_every=video_every,
        video_steps=video_steps,
    )
    return execute(plan, workers=workers, scheduler=scheduler, plots=plots, progress=progress)


def execute(
    plan: Plan,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    plots: bool = True,
    progress: bool = True,
) -> pd.DataFrame:
    """Run what the plan's table does not hold yet, then read the table and draw the plots.

    The cluster is reached before anything is written, so an unreachable scheduler leaves DIR as
    it was."""
    cells = plan.grid.cells()
    results = plan.out / RESULTS
    done = set(finished_runs(results))
    todo = [c for c in cells if c.run_id not in done]
    kept = len(cells) - len(todo)
    if todo:
        with connect(scheduler, workers) as (client, where):
            write_atomic(plan.out / MANIFEST, json.dumps(_manifest(plan), indent=1) + "\n")
            table = ResultsTable(results, plan.grid.names)
            try:
                table.open()
            except ValueError as exc:
                raise SweepError(f"--resume: {exc}") from None
            bar = _Bar(len(cells), kept, progress)
            if progress:
                bar.bar.write(f"sweep: {len(todo)} runs to do ({kept} already done) on {where}")

            def on_done(output: RunOutput) -> None:
                _write_outputs(plan.out, output)
                table.append(output.row)

            try:
                _run_on(client, plan.specs(todo), on_done, bar)
            finally:
                bar.close()
                table.close()
    text = [p.name for p, _ in plan.grid.params if p.kind is str]
    df = read_results(results, text)
    order = {c.run_id: i for i, c in enumerate(cells)}
    df = df.iloc[sorted(range(len(df)), key=lambda i: order.get(df["run_id"].iat[i], len(order)))]
    df = df.reset_index(drop=True)
    df.attrs.update(ran=len(todo), kept=kept, plots=[])
    if plots and len(df):
        from swarmphys.sweeps.plots import plot_sweep

        df.attrs["plots"] = [str(p) for p in plot_sweep(df, plan.grid, plan.scenario, plan.out)]
    return df
