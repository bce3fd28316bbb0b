"""Mutation testing as a benchmark: for every module of the package but rendering and the CLI,
how many of a sample of plausible mistakes (`benchmarks/mutants.py`) the tests notice.

    nice -n 15 .venv/bin/python benchmarks/mutation.py                    # 12 mutants a module
    nice -n 15 .venv/bin/python benchmarks/mutation.py --per-module 40 --only swarmphys/phases
    nice -n 15 .venv/bin/python benchmarks/mutation.py --tests-from 5f669db  # that commit's tests
    .venv/bin/python benchmarks/mutation.py --coverage-data F --survivors S  # reuse a test map

Everything runs on temporary copies of the repository (the working tree's files; tests/ from
--tests-from when given), one per job, so no mutant is left behind. First the whole suite runs
once under coverage with a context per test: the map of which tests run which line. Then each
mutant is written into a copy and only the tests that run its lines are run against it,
stopping at the first failure: a failure or a timeout kills the mutant. The map holds the fast
lane (`-m "not slow"`); with --with-runs the whole runs too, run after the fast tests up to
--slow-budget seconds a mutant. A mutant no test runs survives as `unreached`.
Mutants listed in `benchmarks/mutation_equivalent.toml` (with the reason they change nothing
observable) are counted apart. Prints one Markdown row per module; progress goes to stderr.
"""

from __future__ import annotations

import argparse
import collections
import os
import queue
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from mutants import Mutant, mutants, sample

ROOT = Path(__file__).resolve().parent.parent
PY = str(ROOT / ".venv" / "bin" / "python")
EXCLUDED = ("swarmphys/render/", "swarmphys/cli/")
EQUIVALENT = ROOT / "benchmarks" / "mutation_equivalent.toml"
PYTEST = ["-q", "-x", "-p", "no:cacheprovider", "-p", "no:xdist", "--hypothesis-seed=0", "--timeout=300"]


@dataclass(frozen=True)
class Verdict:
    mutant: Mutant
    status: str  # killed, timeout, survived, unreached, equivalent
    seconds: float
    by: str = ""  # the test that failed


def _copy_tree(dst: Path, tests_from: str | None) -> None:
    """The working tree's tracked and untracked files (not ignored ones) into dst."""
    files = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT, capture_output=True, check=True
    ).stdout.split(b"\0")
    for f in files:
        if not f:
            continue
        rel = f.decode()
        if tests_from and rel.startswith("tests/"):
            continue
        src = ROOT / rel
        if src.is_file():
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / rel)
    if tests_from:
        archive = subprocess.run(
            ["git", "archive", tests_from, "tests"], cwd=ROOT, capture_output=True, check=True
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(dst)], input=archive, check=True)


def _env(tree: Path) -> dict[str, str]:
    env = dict(os.environ, PYTHONPATH=str(tree), PYTHONDONTWRITEBYTECODE="1", SDL_VIDEODRIVER="dummy")
    env.pop("CI", None)
    return env


# A pytest plugin for the coverage run: each test's lines recorded under its node id. (Coverage's
# own `dynamic_context = test_function` names a Hypothesis test after the engine's method
# `test_function`, which loses every property test.)
_CONTEXTS = """import coverage


def _switch(name):
    cov = coverage.Coverage.current()
    if cov is not None:
        cov.switch_context(name)


def pytest_runtest_setup(item):
    _switch(item.nodeid)


def pytest_runtest_teardown(item):
    _switch("")
"""


def _coverage_map(tree: Path, jobs: int, with_runs: bool) -> Path:
    """Run the suite once under coverage, one context per test (its node id); the data file.
    The whole runs (tests/runs/, marked slow) only `with_runs`."""
    rc = tree / "covrc"
    # the data files go beside the copy, not into it: the suite fails a test that leaves a file
    # in the repository's folders, and a subprocess's data file would be one
    data = tree.parent / f"{tree.name}-coverage" / ".coverage"
    data.parent.mkdir(exist_ok=True)
    rc.write_text(f"[run]\nsource = swarmphys\nparallel = true\npatch = subprocess\ndata_file = {data}\n")
    (tree / "mutation_contexts.py").write_text(_CONTEXTS)
    cov = str(ROOT / ".venv" / "bin" / "coverage")
    args = ["-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "mutation_contexts", "--hypothesis-seed=0"]
    args += ["-n", str(jobs), "--dist", "loadgroup"]
    if not with_runs:
        args += ["-m", "not slow"]
    print(f"coverage map: the suite under coverage in {tree} ...", file=sys.stderr)
    subprocess.run([cov, "run", f"--rcfile={rc}", *args], cwd=tree, env=_env(tree))
    subprocess.run([cov, "combine", f"--rcfile={rc}", "-q"], cwd=tree, env=_env(tree), check=True)
    return data


def _line_tests(data_file: Path) -> dict[str, dict[int, set[str]]]:
    """Module path (swarmphys/...) -> line -> the pytest node ids of the tests that run it."""
    import coverage

    data = coverage.CoverageData(str(data_file))
    data.read()
    out: dict[str, dict[int, set[str]]] = {}
    for f in data.measured_files():
        rel = f[f.rindex("swarmphys/") :] if "swarmphys/" in f else f
        lines = out.setdefault(rel, {})  # maps of several trees (combined files) merge
        for line, ctxs in data.contexts_by_lineno(f).items():
            lines.setdefault(line, set()).update(c for c in ctxs if c.startswith("tests/"))
    return out


def _own_tests(path: str) -> list[str]:
    """The test file named for a module (tests/unit/test_<name>.py; the package's __init__ is
    `init`, a subpackage's its folder's name): it always judges the module's mutants, since a
    test that checks import-time behaviour in a subprocess is invisible to the coverage map."""
    p = Path(path)
    name = p.stem if p.stem != "__init__" else ("init" if p.parent.name == "swarmphys" else p.parent.name)
    own = ROOT / "tests" / "unit" / f"test_{name}.py"
    return [str(own.relative_to(ROOT))] if own.is_file() else []


def _tests_for(m: Mutant, line_map: dict[str, dict[int, set[str]]]) -> set[str]:
    """The tests that run the mutant's lines; for a line run only at import (a constant, a
    default), the module's tests; for a module no test runs a line of (definitions only), the
    tests of the modules that import it."""
    lines = line_map.get(m.path, {})
    ids: set[str] = set(_own_tests(m.path))
    for k in range(m.line, m.end_line + 1):
        ids |= lines.get(k, set())
    if ids or m.line not in lines:  # tests that run it, or none at all (the line never runs)
        return ids
    ids = set().union(*lines.values())
    if not ids:
        dotted = m.path[:-3].replace("/", ".")
        for other, other_lines in line_map.items():
            src = ROOT / other
            if other != m.path and src.exists() and f"{dotted} import" in src.read_text(encoding="utf-8"):
                ids |= set().union(*other_lines.values()) if other_lines else set()
    return ids


def _equivalent() -> dict[str, str]:
    if not EQUIVALENT.exists():
        return {}
    table = tomllib.loads(EQUIVALENT.read_text())
    return {e["mutant"]: e["why"] for e in table.get("equivalent", [])}


def _run(tree: Path, ids: list[str], timeout: float) -> tuple[str, str]:
    """killed / timeout / survived, and the first failing test."""
    for d in (tree / ".hypothesis",):
        shutil.rmtree(d, ignore_errors=True)
    try:
        proc = subprocess.run(
            [PY, "-m", "pytest", *PYTEST, *ids],
            cwd=tree,
            env=_env(tree),
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return "timeout", ""
    if proc.returncode == 0:
        return "survived", ""
    failed = next(
        (ln.split()[1] for ln in proc.stdout.splitlines() if ln.startswith(("FAILED", "ERROR"))), ""
    )
    return "killed", failed


def _judge(m: Mutant, tree: Path, line_map: dict[str, dict[int, set[str]]], slow_budget: float) -> Verdict:
    t0 = time.perf_counter()
    ids = sorted(_tests_for(m, line_map))
    if not ids:
        return Verdict(m, "unreached", 0.0)
    src = tree / m.path
    original = src.read_bytes()
    src.write_bytes(m.apply(original))
    try:
        fast = [i for i in ids if not i.startswith("tests/runs/")]
        # a whole run's file at once: its module-scoped fixture (the run) is credited in the map
        # to the first test that uses it, though every test of the file checks its result
        slow = sorted({i.split("::")[0] for i in ids if i.startswith("tests/runs/")})
        status, by = ("survived", "")
        if fast:
            status, by = _run(tree, fast, 600.0)
        if status == "survived" and slow:
            status, by = _run(tree, slow, slow_budget)
            if status == "timeout":  # the budget ran out, not the mutant: nothing failed
                status = "survived"
    finally:
        src.write_bytes(original)
    return Verdict(m, status, time.perf_counter() - t0, by)


def _diff(m: Mutant) -> str:
    """The mutant as the lines it changes, before and after."""
    source = (ROOT / m.path).read_bytes()
    lo = source.rfind(b"\n", 0, m.start) + 1
    hi = source.find(b"\n", m.end)
    old = source[lo:hi].decode()
    new = m.apply(source)[lo : hi + len(m.text.encode()) - (m.end - m.start)].decode()
    return (
        f"{m.key}\n"
        + "".join(f"- {ln}\n" for ln in old.splitlines())
        + "".join(f"+ {ln}\n" for ln in new.splitlines())
    )


def _log_verdicts(log: Path) -> dict[tuple[str, int], str]:
    """(mutant key, its occurrence) -> status, from an earlier run's progress lines."""
    out: dict[tuple[str, int], str] = {}
    count: collections.Counter[str] = collections.Counter()
    for line in log.read_text().splitlines():
        m = re.match(r"\[\d+/\d+ \d+ s\] (\w+): (.+)$", line)
        if m:
            count[m.group(2)] += 1
            out[(m.group(2), count[m.group(2)])] = m.group(1)
    return out


def _score(c: collections.Counter[str]) -> float:
    """Killed (a failure or a timeout) of the mutants judged, equivalent ones left out."""
    judged = c["killed"] + c["timeout"] + c["survived"] + c["unreached"]
    return (c["killed"] + c["timeout"]) / judged if judged else 1.0


def _row(module: str, c: collections.Counter[str]) -> str:
    judged = c["killed"] + c["timeout"] + c["survived"] + c["unreached"]
    score = _score(c)
    cells = [c["killed"] + c["timeout"], c["survived"], c["unreached"], c["equivalent"]]
    pct = "100%" if score == 1.0 else f"{score:.1%}"  # 99.8 % is not rounded up to 100 %
    return f"| {module} | {judged + c['equivalent']} | " + " | ".join(map(str, cells)) + f" | {pct} |"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--per-module", type=int, default=12, help="mutants drawn per module (default 12)")
    ap.add_argument("--seed", type=int, default=0, help="the draw of mutants (default 0)")
    ap.add_argument("--only", action="append", default=[], help="modules under this path (repeatable)")
    ap.add_argument("--jobs", type=int, default=2, help="mutants judged at once (default 2)")
    ap.add_argument("--slow-budget", type=float, default=120.0, help="seconds of whole runs per mutant")
    ap.add_argument("--tests-from", help="a commit whose tests/ to use instead of the working tree's")
    ap.add_argument("--with-runs", action="store_true", help="map the whole runs too (about an hour)")
    ap.add_argument("--coverage-data", type=Path, help="a combined coverage file to reuse as the test map")
    ap.add_argument("--survivors", type=Path, help="write the surviving mutants here, one per line")
    ap.add_argument("--from-log", type=Path, help="take the verdicts of an earlier run's progress log")
    ap.add_argument("--recheck", action="store_true", help="with --from-log: judge its survivors again")
    ap.add_argument("--key", action="append", default=[], help="only the mutant with this key (repeatable)")
    ap.add_argument("--tests", action="append", default=[], help="run these, not the map's tests")
    ap.add_argument("--show", action="store_true", help="print the chosen mutants as diffs and stop")
    a = ap.parse_args()
    equivalent = _equivalent()
    earlier = _log_verdicts(a.from_log) if a.from_log else None
    with tempfile.TemporaryDirectory(prefix="mutation-") as tmp:
        modules = sorted(
            str(p.relative_to(ROOT))
            for p in (ROOT / "swarmphys").rglob("*.py")
            if not str(p.relative_to(ROOT)).startswith(EXCLUDED)
        )
        if a.only:
            modules = [m for m in modules if any(m.startswith(o) for o in a.only)]
        todo: list[Mutant] = []
        for mod in modules:
            todo += sample(mutants(mod, (ROOT / mod).read_bytes()), a.per_module, a.seed)
        if a.key:
            todo = [m for m in todo if m.key in a.key]
            missing = sorted(set(a.key) - {m.key for m in todo})
            if missing:
                print("not in the sample: " + "; ".join(missing), file=sys.stderr)
                return 2
        if a.show:
            for m in todo:
                print(_diff(m))
            return 0
        verdicts: list[Verdict] = []
        work: queue.Queue[Mutant] = queue.Queue()
        seen_keys: collections.Counter[str] = collections.Counter()
        for m in todo:
            seen_keys[m.key] += 1
            before = (earlier or {}).get((m.key, seen_keys[m.key]))
            if m.key in equivalent:
                verdicts.append(Verdict(m, "equivalent", 0.0))
            elif before is not None and (before in ("killed", "timeout") or not a.recheck):
                verdicts.append(Verdict(m, before, 0.0))
            elif earlier is not None and before is None and not a.recheck:
                verdicts.append(Verdict(m, "not in log", 0.0))
            else:
                work.put(m)
        print(f"{len(todo)} mutants of {len(modules)} modules, {work.qsize()} to judge", file=sys.stderr)
        trees = [Path(tmp) / f"w{k}" for k in range(max(1, a.jobs))] if work.qsize() else []
        for t in trees:
            _copy_tree(t, a.tests_from)
        line_map: dict[str, dict[int, set[str]]] = collections.defaultdict(dict)
        if a.tests:  # every chosen mutant's lines run exactly the tests named
            for m in todo:
                line_map[m.path].update({ln: set(a.tests) for ln in range(m.line, m.end_line + 1)})
        elif trees:
            data = a.coverage_data or _coverage_map(trees[0], max(1, a.jobs), a.with_runs)
            line_map.update(_line_tests(data))
        lock = threading.Lock()
        t0 = time.perf_counter()

        def worker(tree: Path) -> None:
            while True:
                try:
                    m = work.get_nowait()
                except queue.Empty:
                    return
                if m.key in equivalent:
                    v = Verdict(m, "equivalent", 0.0)
                else:
                    v = _judge(m, tree, line_map, a.slow_budget)
                with lock:
                    verdicts.append(v)
                    n = len(verdicts)
                    print(
                        f"[{n}/{len(todo)} {time.perf_counter() - t0:.0f} s] {v.status}: {m.key}",
                        file=sys.stderr,
                    )

        threads = [threading.Thread(target=worker, args=(t,)) for t in trees]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
    took = time.perf_counter() - t0
    by_mod: dict[str, collections.Counter[str]] = collections.defaultdict(collections.Counter)
    for v in verdicts:
        by_mod[v.mutant.path][v.status] += 1
    total: collections.Counter[str] = collections.Counter()
    print(
        f"Tests: {a.tests_from or 'working tree'}; {a.per_module} mutants a module "
        f"(seed {a.seed}); {took:.0f} s\n"
    )
    print("| module | mutants | killed | survived | unreached | equivalent | killed of the rest |")
    print("|---|---|---|---|---|---|---|")
    for mod in modules:
        if a.key and not by_mod[mod]:
            continue
        print(_row(mod, by_mod[mod]))
        total.update(by_mod[mod])
    print(_row("**all**", total))
    below = [m for m in modules if by_mod[m] and _score(by_mod[m]) < 0.9]
    print(f"\nModules under 90 %: {len(below)} of {len(modules)}")
    if not a.only and not a.key:  # an entry whose line moved names no mutant any more
        drawn = {v.mutant.key for v in verdicts}
        stale = sorted(k for k in equivalent if k not in drawn)
        if stale:
            print(
                f"{len(stale)} entries of {EQUIVALENT.name} name no mutant of this sample: "
                + "; ".join(stale)
            )
    absent = sum(1 for v in verdicts if v.status == "not in log")
    if absent:
        print(f"{absent} mutants of this sample are not in {a.from_log} (not judged; use --recheck)")
    survivors = sorted(
        (v for v in verdicts if v.status in ("survived", "unreached")), key=lambda v: v.mutant.key
    )
    if a.survivors:
        a.survivors.write_text("".join(f"{v.status}: {v.mutant.key} -> {v.mutant.text}\n" for v in survivors))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
