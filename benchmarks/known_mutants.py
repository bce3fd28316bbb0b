"""Apply each mutation that issue 10 found surviving the suite to a copy of the repository, run the
tests there, and print a Markdown table: is each mutant killed, and by which test first.

    .venv/bin/python benchmarks/known_mutants.py                 # the tests of the working tree
    .venv/bin/python benchmarks/known_mutants.py --tests-from b76f82d   # the tests of a commit
    .venv/bin/python benchmarks/known_mutants.py --only press,margin --all

The source (swarmphys/) is always the working tree's, mutated; only tests/ comes from
--tests-from. Every run uses --hypothesis-seed=0 and -p no:randomly, so it is repeatable.
A benchmark, not a test: it runs the suite once per mutant (about a minute each for a survivor).
"""

from __future__ import annotations

import argparse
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
        "swarmphys/controller.py",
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
        "swarmphys/controller.py",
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


def _run(m: Mutant, tests_from: str | None, stop_first: bool, pytest_args: list[str]) -> tuple[bool, str, float]:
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


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tests-from", help="take tests/ from this commit (e.g. b76f82d)")
    ap.add_argument("--only", help="comma-separated mutant names: " + ",".join(m.name for m in MUTANTS))
    ap.add_argument("--all", action="store_true", help="run every test, list every failing one (no -x)")
    ap.add_argument("pytest_args", nargs="*", help="passed on to pytest (e.g. a test file)")
    a = ap.parse_args()
    chosen = [m for m in MUTANTS if not a.only or m.name in a.only.split(",")]
    print(f"Tests: {a.tests_from or 'working tree'}; source: working tree, one mutation at a time.\n")
    print("| mutant | file | what | killed | failing tests (first) | s |")
    print("|---|---|---|---|---|---|")
    for m in chosen:
        print(f"mutant {m.name} ...", file=sys.stderr)
        killed, failing, took = _run(m, a.tests_from, not a.all, a.pytest_args)
        print(f"| {m.name} | {m.path} | {m.what} | {'yes' if killed else 'NO'} | {failing} | {took:.0f} |")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
