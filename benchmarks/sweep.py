"""The cost of running a sweep on Dask: the same 16 runs one after another in this process, on a
`concurrent.futures.ProcessPoolExecutor(2)`, and through `swarmphys.sweep`'s Dask path on a
LocalCluster of 2 (and 1) single-threaded workers. Prints Markdown tables.

    nice -n 10 .venv/bin/python benchmarks/sweep.py [--repeat 3] [--scenario hall-100x60]

Every mode does the same driver work per run (state file, row appended to a results table), and
every pool or cluster is started and warmed (imports done) before its clock starts; start-up
times are reported apart. All processes run with the thread settings Dask gives its workers
(one BLAS thread), and the pool spawns its processes as Dask does. The repetitions rotate the
order of the modes so that a change of the machine's load does not always hit the same one.
"""

from __future__ import annotations

import argparse
import contextlib
import multiprocessing
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import psutil

from swarmphys.sweeps.cluster import connect
from swarmphys.sweeps.runner import Plan, _write_outputs, execute, plan_sweep
from swarmphys.sweeps.table import ResultsTable
from swarmphys.sweeps.task import RunOutput, RunSpec, run_spec


def _warm() -> None:
    """Import what a run needs (the pool's initializer, and run on every Dask worker)."""
    import swarmphys.sweeps.task  # noqa: F401  # imported for its side effect: a warm process


def _sleep(seconds: float) -> float:
    time.sleep(seconds)
    return seconds


def cpu_seconds() -> float:
    """CPU time (user + system) of this process and all its live descendants: the pool's and the
    LocalClusters' workers live through the whole benchmark, so differences are each mode's work."""
    me = psutil.Process()
    total = 0.0
    for proc in [me, *me.children(recursive=True)]:
        with contextlib.suppress(psutil.NoSuchProcess):
            t = proc.cpu_times()
            total += t.user + t.system
    return total


def _noop(x: int) -> int:
    return x


def _fresh_plan(args: argparse.Namespace, root: Path, tag: str) -> Plan:
    return plan_sweep(
        args.scenario,
        out=root / tag,
        radius=args.radius,
        visibility=args.visibility,
        seeds=args.seeds,
    )


def _driver(plan: Plan) -> tuple[ResultsTable, Callable[[RunOutput], None]]:
    table = ResultsTable(plan.out / "results.csv", plan.grid.names).open()

    def done(output: RunOutput) -> None:
        _write_outputs(plan.out, output)
        table.append(output.row)

    return table, done


def sequential(plan: Plan) -> tuple[float, list[float]]:
    specs = plan.specs(plan.grid.cells())
    table, done = _driver(plan)
    t0 = time.perf_counter()
    outs = []
    for spec in specs:
        outs.append(run_spec(spec))
        done(outs[-1])
    wall = time.perf_counter() - t0
    table.close()
    return wall, [o.row["wall_time_s"] for o in outs]


def pooled(plan: Plan, pool: ProcessPoolExecutor) -> tuple[float, list[float]]:
    specs: Sequence[RunSpec] = plan.specs(plan.grid.cells())
    table, done = _driver(plan)
    t0 = time.perf_counter()
    times = []
    for fut in as_completed([pool.submit(run_spec, s) for s in specs]):
        out = fut.result()
        done(out)
        times.append(out.row["wall_time_s"])
    wall = time.perf_counter() - t0
    table.close()
    return wall, times


def dask(plan: Plan, address: str) -> tuple[float, list[float]]:
    t0 = time.perf_counter()
    df = execute(plan, scheduler=address, plots=False, progress=False)
    wall = time.perf_counter() - t0
    assert len(df) == len(plan.grid.cells()) and (df["error"] == "").all()
    return wall, [float(x) for x in df["wall_time_s"]]


def _same_environment_as_dask_workers() -> None:
    """Dask's nanny starts each worker with OMP/MKL/OPENBLAS_NUM_THREADS=1 (its config
    `distributed.nanny.pre-spawn-environ`); give this process, and so the pool it spawns, the
    same, or the comparison measures BLAS thread contention instead of the engines. numpy reads
    them when it is loaded, so the benchmark starts itself again with them set."""
    import dask
    import distributed  # noqa: F401  # loads distributed's defaults into dask.config

    env = {k: str(v) for k, v in dask.config.get("distributed.nanny.pre-spawn-environ").items()}
    if any(os.environ.get(k) != v for k, v in env.items()):
        os.environ.update(env)
        os.execv(sys.executable, [sys.executable, *sys.argv])


def main() -> None:
    _same_environment_as_dask_workers()
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default="hall-100x60")
    ap.add_argument("--radius", default="0.15,0.25")
    ap.add_argument("--visibility", default="5,5.5,6,7")
    ap.add_argument("--seeds", default="2")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()

    log = sys.stderr
    with tempfile.TemporaryDirectory(prefix="swarmphys-bench-") as tmp:
        root = Path(tmp)
        n_runs = len(_fresh_plan(a, root, "probe").grid.cells())
        _warm()
        t0 = time.perf_counter()
        pool = ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"), initializer=_warm)
        list(pool.map(_sleep, [0.5, 0.5]))  # both processes up and warm
        pool_start = time.perf_counter() - t0 - 0.5
        stack = contextlib.ExitStack()
        address: dict[int, str] = {}
        starts: dict[int | str, float] = {}
        for n in (2, 1):
            t0 = time.perf_counter()
            c, _ = stack.enter_context(connect(workers=n))  # the sweep's own LocalCluster
            c.run(_warm)
            starts[n] = time.perf_counter() - t0
            address[n] = c.scheduler.address
            t1 = time.perf_counter()
            c.gather([c.submit(_noop, i, pure=False) for i in range(200)])
            starts[f"noop_{n}"] = (time.perf_counter() - t1) / 200 * 1000

        modes: list[tuple[str, Callable[[Plan], tuple[float, list[float]]]]] = [
            ("sequential, 1 process", sequential),
            ("ProcessPoolExecutor(2)", lambda p: pooled(p, pool)),
            ("Dask LocalCluster, 2 workers", lambda p: dask(p, address[2])),
            ("Dask LocalCluster, 1 worker", lambda p: dask(p, address[1])),
        ]
        walls: dict[str, list[float]] = {m: [] for m, _ in modes}
        work: dict[str, list[float]] = {m: [] for m, _ in modes}
        cpu: dict[str, list[float]] = {m: [] for m, _ in modes}
        for rep in range(a.repeat):
            order = modes[rep % len(modes) :] + modes[: rep % len(modes)]
            for k, (name, fn) in enumerate(order):
                plan = _fresh_plan(a, root, f"r{rep}m{k}")
                c0 = cpu_seconds()
                wall, times = fn(plan)
                cpu[name].append(cpu_seconds() - c0)
                walls[name].append(wall)
                work[name].append(sum(times))
                print(
                    f"repeat {rep + 1}: {name}: {wall:.2f} s "
                    f"(runs {sum(times):.2f} s, cpu {cpu[name][-1]:.2f} s)",
                    file=log,
                    flush=True,
                )
        pool.shutdown()
        stack.close()

    med = {m: statistics.median(w) for m, w in walls.items()}
    seq, pool_m = med["sequential, 1 process"], med["ProcessPoolExecutor(2)"]
    d2 = med["Dask LocalCluster, 2 workers"]
    print(f"{n_runs} runs of {a.scenario} (radius {a.radius}, visibility {a.visibility}, seeds {a.seeds}); ")
    print(f"median of {a.repeat} repetitions, every repetition in the same process, modes rotated.\n")
    print(
        "| mode | wall s (median) | each repetition | run time s (sum) | CPU s, all processes (median) "
        "| vs sequential | vs pool |"
    )
    print("|---|---|---|---|---|---|---|")
    for name, _ in modes:
        each = ", ".join(f"{w:.2f}" for w in walls[name])
        print(
            f"| {name} | {med[name]:.2f} | {each} | {statistics.median(work[name]):.2f} "
            f"| {statistics.median(cpu[name]):.2f} "
            f"| {seq / med[name]:.2f}x | {med[name] / pool_m:.3f} |"
        )
    dask2, dask1 = walls["Dask LocalCluster, 2 workers"], walls["Dask LocalCluster, 1 worker"]
    ratios = [d / p for d, p in zip(dask2, walls["ProcessPoolExecutor(2)"], strict=True)]
    cpu_ratios = [
        d / p for d, p in zip(cpu["Dask LocalCluster, 2 workers"], cpu["ProcessPoolExecutor(2)"], strict=True)
    ]
    over1 = [(w - s) / n_runs * 1000 for w, s in zip(dask1, work["Dask LocalCluster, 1 worker"], strict=True)]
    over_seq = [(w - s) / n_runs * 1000 for w, s in zip(dask1, walls["sequential, 1 process"], strict=True)]

    def listed(xs: list[float], fmt: str, unit: str = "") -> str:
        each = ", ".join(format(x, fmt) for x in xs)
        return f"{each}{unit} (median {format(statistics.median(xs), fmt)}{unit})"

    starts_text = (
        f"LocalCluster(2) {starts[2]:.2f} s, LocalCluster(1) {starts[1]:.2f} s, pool(2) {pool_start:.2f} s"
    )
    rows = [
        (
            "Dask (2 workers) / ProcessPoolExecutor(2), wall time per repetition",
            listed(ratios, ".3f"),
            "within 1.05",
        ),
        ("the same, CPU time of all processes (load-independent)", listed(cpu_ratios, ".3f"), ""),
        (
            "Dask overhead per run, 1 worker: (wall - sum of run times) / runs",
            listed(over1, ".1f", " ms"),
            "< 50 ms",
        ),
        ("Dask 1 worker - sequential, per run", listed(over_seq, ".1f", " ms"), ""),
        (
            "empty task through Dask (200 of them)",
            f"1 worker {starts['noop_1']:.1f} ms, 2 workers {starts['noop_2']:.1f} ms",
            "",
        ),
        (
            "speed-up, 2 workers over sequential",
            f"Dask {seq / d2:.2f}x, pool {seq / pool_m:.2f}x",
            "~1.1-1.3x",
        ),
        ("start-up (processes up, imports done)", starts_text, ""),
    ]
    print()
    print("| figure | value | goal |")
    print("|---|---|---|")
    for row in rows:
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
