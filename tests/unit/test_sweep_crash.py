"""A sweep killed at any point leaves a directory it can resume: fault injection at every write.

The sweep's driver commits its outputs with two kinds of system call: `os.replace` (the manifest,
a state file, a rewritten table) and `os.write` (a row appended to the table). A forked driver
is killed with SIGKILL right after the k-th of them, for every k of a whole sweep; then the sweep
is resumed in this process. The runs themselves are replaced by an in-process stand-in (no
Dask): what is under test is the order of the writes and the resume, not the runs.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
from collections.abc import Iterator
from pathlib import Path

import pytest

import swarmphys.sweeps.runner as runner
from swarmphys.sweeps.table import ResultsTable, finished_runs, read_results
from tests.floors.builders import TINY_TOML

CELLS = {"r0.05_v0.7_s1", "r0.05_v0.7_s2", "r0.06_v0.7_s1", "r0.06_v0.7_s2"}


@contextlib.contextmanager
def _in_process(scheduler: str | None, workers: int | None) -> Iterator[tuple[None, str]]:
    yield None, "this process"


def _run_on(ran: list[str]):
    def run_on(client, specs, on_done, bar) -> None:
        for s in specs:
            row = {p.name: v for p, v in s.overrides}
            row.update(seed=s.seed, run_id=s.run_id, complete=True, robots=7, error="")
            ran.append(s.run_id)
            on_done(runner.RunOutput(row, state_json=json.dumps({"run_id": s.run_id}) + "\n"))

    return run_on


def _sweep(scenario: Path, out: Path, monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """Run (or resume) the sweep with the stand-in runs; the run ids it ran."""
    ran: list[str] = []
    monkeypatch.setattr(runner, "connect", _in_process)
    monkeypatch.setattr(runner, "_run_on", _run_on(ran))
    plan = runner.plan_sweep(scenario, out=out, radius="0.05,0.06", visibility="0.7", seeds=2, resume=True)
    runner.execute(plan, plots=False, progress=False)
    return ran


def _killed_at(k: int, scenario: Path, out: Path, monkeypatch: pytest.MonkeyPatch) -> int:
    """Fork a driver that SIGKILLs itself right after its k-th committing write; its status."""
    pid = os.fork()
    if pid == 0:  # the child: count the commits, die at the k-th, never return into pytest
        try:
            real_replace, real_write, count = os.replace, os.write, [0]

            def tick() -> None:
                count[0] += 1
                if count[0] == k:
                    os.kill(os.getpid(), signal.SIGKILL)

            def replace(src, dst):
                real_replace(src, dst)
                tick()

            def write(fd, data):
                n = real_write(fd, data)
                tick()
                return n

            monkeypatch.setattr(os, "replace", replace)
            monkeypatch.setattr(os, "write", write)
            _sweep(scenario, out, monkeypatch)
        finally:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    return status


def test_kill_9_between_any_two_writes_then_resume_runs_every_cell_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Catches a row appended before its run's state file (a row without its file after a kill),
    a resume that reruns a finished cell or skips an unfinished one, and a resume that rewrites
    the rows already there. The sweep of four cells commits 10 times: the manifest, the header,
    then a state file and a row per cell."""
    scenario = tmp_path / "tiny.toml"
    scenario.write_text(TINY_TOML)
    commits = 2 + 2 * len(CELLS)
    for k in range(1, commits + 1):
        out = tmp_path / f"kill-{k}"
        status = _killed_at(k, scenario, out, monkeypatch)
        assert os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGKILL, k
        results = out / "results.csv"
        done = finished_runs(results)
        assert len(done) == max(0, (k - 2) // 2), k  # a row only once its state file is in place
        for rid in done:  # a row in the table means its state file is there, whole
            assert json.loads((out / "runs" / f"{rid}.json").read_text()) == {"run_id": rid}
        before = results.read_bytes() if results.exists() else b""
        ran = _sweep(scenario, out, monkeypatch)
        assert sorted(ran) == sorted(CELLS - set(done)), k  # exactly the unfinished cells ran
        df = read_results(results)
        assert sorted(df["run_id"]) == sorted(CELLS), k  # every cell exactly once
        assert results.read_bytes().startswith(before), k  # no finished row rewritten
    # and with no kill at all, nothing is left to do on a resume
    assert _sweep(scenario, tmp_path / f"kill-{commits}", monkeypatch) == []


def test_a_row_cut_at_any_byte_is_dropped_and_the_rest_kept(tmp_path: Path) -> None:
    """Catches a repair that cuts one byte too many or too few, or keeps a partial row whose
    prefix happens to parse (a number cut short is still a number): the last row cut at every
    offset of its line, from its first byte to the one before its newline."""
    path = tmp_path / "results.csv"
    with ResultsTable(path, ["radius", "visibility"]) as t:
        t.append({"radius": 0.25, "visibility": 5.0, "seed": 1, "robots": 25, "run_id": "a"})
        t.append({"radius": 0.25, "visibility": 5.0, "seed": 2, "robots": 26, "run_id": "b"})
    whole = path.read_bytes()
    keep = whole[: whole.rindex(b"\n", 0, len(whole) - 1) + 1]  # header and row a
    last = whole[len(keep) :]
    for cut in range(len(last) - 1):
        path.write_bytes(keep + last[:cut])
        assert finished_runs(path) == ["a"], cut
        t = ResultsTable(path, ["radius", "visibility"]).open()
        assert t.run_ids == ["a"] and t.dropped_tail == cut, cut
        t.append({"radius": 0.25, "visibility": 5.0, "seed": 2, "robots": 26, "run_id": "b"})
        t.close()
        assert path.read_bytes() == whole, cut
