"""Mutation testing as a benchmark: how many mutants of swarmphys/algorithms/ and swarmphys/world.py
survive the tests. Prints Markdown tables; progress goes to stderr.

    .venv/bin/python benchmarks/mutation.py                       # mutmut, settings [tool.mutmut]
    .venv/bin/python benchmarks/mutation.py --tests-from b76f82d  # the same, tests of a commit
    .venv/bin/python benchmarks/mutation.py --known               # the six named mutants
    .venv/bin/python benchmarks/mutation.py --known --only press,margin --all tests/runs/test_run.py

Everything runs on a temporary copy of the repository (the working tree's files; tests/ from
--tests-from when given), so no mutant and no mutmut state is left behind. The source is always
the working tree's. mutmut (3.x) runs the fast test subset of pyproject.toml's [tool.mutmut] with
--hypothesis-seed=0, and only the tests that reach each mutated function; `--known` applies each
named mutation in turn and runs the whole suite (-x: until the first failure, unless --all).
Run it under `nice`: the machine is shared.
"""

from __future__ import annotations

import argparse
import collections
import io
import os
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Mutant:
    name: str
    path: str
    old: str
    new: str
    what: str


MUTANTS = (
    Mutant(
        "press",
        "swarmphys/world.py",
        "self._event(rid, body, -n[0], -n[1], other)",
        "self._event(rid, body, n[0], n[1], other)",
        "the pressed-sensor index reversed (`World._press` passes n, not -n)",
    ),
    Mutant(
        "ignore-press",
        "swarmphys/control/straight.py",
        "press = w.pressed(rid)",
        "press = None",
        "the controller ignores presses (`test_drive` never reads `w.pressed`)",
    ),
    Mutant(
        "reach",
        "swarmphys/metrics.py",
        "reach = r_v + tile * math.sqrt(0.5) + 1e-9 * (1 + r_v)",
        "reach = (r_v + tile * math.sqrt(0.5) + 1e-9 * (1 + r_v)) / 2",
        "the wall-pruning reach of `metrics.coverage_report` halved",
    ),
    Mutant(
        "connected",
        "swarmphys/simulation.py",
        r'"connected": [^\n]*(\n\s+if [^\n]*\n\s+else [^\n]*)?\n',
        '"connected": True,\n',
        "`connected` always True",
    ),
    Mutant(
        "baseline",
        "swarmphys/algorithms/coverage.py",
        "self._push(EdgeItem(a, c, side))",
        "pass",
        "the `incremental=False` baseline queues no fence side",
    ),
    Mutant(
        "margin",
        "swarmphys/control/drives.py",
        "margin: float = 0.97",
        "margin: float = 0.90",
        "controller margin 0.97 -> 0.90 (+16 % robots)",
    ),
)


def _copy_tree(dst: Path, tests_from: str | None) -> None:
    """The tracked files of the working tree (as they are now), tests/ from a commit if asked."""
    files = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        check=True,
        capture_output=True,
    ).stdout.split(b"\0")
    for raw in files:
        rel = raw.decode()
        src = ROOT / rel
        if not rel or (tests_from and rel.startswith("tests/")) or not os.path.lexists(src):
            continue
        target = dst / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        if src.is_symlink():
            target.symlink_to(os.readlink(src))
        else:
            shutil.copy2(src, target)
    if tests_from:
        tar = subprocess.run(
            ["git", "archive", "--format=tar", tests_from, "tests"], cwd=ROOT, check=True, capture_output=True
        ).stdout
        with tarfile.open(fileobj=io.BytesIO(tar)) as tf:
            tf.extractall(dst, filter="data")
    (dst / ".venv").symlink_to(ROOT / ".venv")  # tests/test_checks.py runs scripts/test.sh


def _mutate(dst: Path, m: Mutant) -> None:
    path = dst / m.path
    text = path.read_text()
    if m.name == "connected":
        new, count = re.subn(m.old, m.new, text)
    else:
        count = text.count(m.old)
        new = text.replace(m.old, m.new)
    if count != 1:
        raise SystemExit(f"mutant {m.name}: expected one match in {m.path}, found {count}")
    path.write_text(new)


def _run_known(
    m: Mutant, tests_from: str | None, stop_first: bool, pytest_args: list[str]
) -> tuple[bool, str, float]:
    """Mutate a copy, run pytest there: (killed, the failing tests, seconds)."""
    with tempfile.TemporaryDirectory(prefix=f"mutant-{m.name}-") as tmp:
        dst = Path(tmp)
        _copy_tree(dst, tests_from)
        _mutate(dst, m)
        env = dict(os.environ, PYTHONPATH=str(dst), SDL_VIDEODRIVER="dummy")
        cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:randomly", "-p", "no:cacheprovider"]
        cmd += ["--hypothesis-seed=0", "-rf", *(["-x"] if stop_first else []), *pytest_args]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, cwd=dst, env=env, capture_output=True, text=True)
        took = time.perf_counter() - t0
    failed = [line.split()[1] for line in proc.stdout.splitlines() if line.startswith("FAILED ")]
    if proc.returncode not in (0, 1):
        failed = failed or [f"(pytest exit {proc.returncode})"]
    killed = proc.returncode != 0
    return killed, ", ".join(failed[:4]) + (f" (+{len(failed) - 4} more)" if len(failed) > 4 else ""), took


STATUSES = ("killed", "timeout", "survived", "no tests", "suspicious", "segfault", "skipped", "not checked")


def _mutmut(tests_from: str | None, max_children: int, survivors: Path | None, workdir: Path | None) -> None:
    """Run mutmut in a copy; one row per mutated file: mutants by status and the score.

    With `workdir` the copy is made there (or, when it already holds one, mutmut resumes in it,
    re-running only what it has not finished) and kept."""
    with tempfile.TemporaryDirectory(prefix="mutmut-") as tmp:
        dst = workdir or Path(tmp)
        if not (dst / "pyproject.toml").exists():
            dst.mkdir(parents=True, exist_ok=True)
            _copy_tree(dst, tests_from)
        mutmut = str(ROOT / ".venv" / "bin" / "mutmut")
        env = dict(os.environ, SDL_VIDEODRIVER="dummy")
        t0 = time.perf_counter()
        with open(dst / "mutmut.log", "a") as log:  # its progress spinner, kept out of the table
            cmd = [mutmut, "run", "--max-children", str(max_children)]
            proc = subprocess.run(cmd, cwd=dst, env=env, stdout=log)
        if proc.returncode != 0:
            sys.stderr.write((dst / "mutmut.log").read_text()[-3000:])
            raise SystemExit(f"mutmut run failed with exit status {proc.returncode}")
        took = time.perf_counter() - t0
        out = subprocess.run(
            [mutmut, "results", "--all", "true"], cwd=dst, env=env, check=True, capture_output=True, text=True
        ).stdout
    counts: dict[str, collections.Counter[str]] = collections.defaultdict(collections.Counter)
    alive = []
    for line in out.splitlines():
        key, _, status = line.strip().rpartition(": ")
        match = re.match(r"(.*?)\.x[_\u01c1]", key)  # module.x_function or module.xǁClassǁmethod
        if not match:
            continue
        counts[match.group(1).replace(".", "/") + ".py"][status] += 1
        if status == "survived":
            alive.append(key)
    if survivors:
        survivors.write_text("".join(f"{k}\n" for k in alive))
    print(f"Tests: {tests_from or 'working tree'}; mutmut over [tool.mutmut] only_mutate; {took:.0f} s\n")
    print("| file | mutants | " + " | ".join(STATUSES) + " | score |")
    print("|---|---|" + "---|" * len(STATUSES) + "---|")
    total: collections.Counter[str] = collections.Counter()
    for path in sorted(counts):
        total.update(counts[path])
        print(_row(path, counts[path]))
    print(_row("**all**", total))
    print("\nscore = (killed + timeout) / mutants; a timeout is a mutant that made the tests hang.")


def _row(name: str, c: collections.Counter[str]) -> str:
    n = sum(c.values())
    score = (c["killed"] + c["timeout"]) / n if n else 0.0
    return f"| {name} | {n} | " + " | ".join(str(c[s]) for s in STATUSES) + f" | {score:.1%} |"


def _known(tests_from: str | None, only: str | None, every: bool, pytest_args: list[str]) -> None:
    chosen = [m for m in MUTANTS if not only or m.name in only.split(",")]
    print(f"Tests: {tests_from or 'working tree'}; source: working tree, one mutation at a time.\n")
    print("| mutant | file | what | killed | failing tests (first) | s |")
    print("|---|---|---|---|---|---|")
    for m in chosen:
        print(f"mutant {m.name} ...", file=sys.stderr)
        killed, failing, took = _run_known(m, tests_from, not every, pytest_args)
        print(f"| {m.name} | {m.path} | {m.what} | {'yes' if killed else 'NO'} | {failing} | {took:.0f} |")
        sys.stdout.flush()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tests-from", help="take tests/ from this commit (e.g. b76f82d)")
    ap.add_argument("--max-children", type=int, default=1, help="mutmut worker processes (default 1)")
    ap.add_argument("--survivors", type=Path, help="write the names of surviving mutmut mutants here")
    ap.add_argument("--workdir", type=Path, help="copy (or resume) in this folder and keep it")
    ap.add_argument("--known", action="store_true", help="the named mutants instead of mutmut's")
    ap.add_argument("--only", help="--known: comma-separated names: " + ",".join(m.name for m in MUTANTS))
    ap.add_argument("--all", action="store_true", help="--known: run every test, list every failing one")
    ap.add_argument("pytest_args", nargs="*", help="--known: passed on to pytest (e.g. a test file)")
    a = ap.parse_args()
    if a.known:
        _known(a.tests_from, a.only, a.all, a.pytest_args)
    else:
        _mutmut(a.tests_from, a.max_children, a.survivors, a.workdir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
