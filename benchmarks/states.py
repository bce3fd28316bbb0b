"""Write the state file of every bundled scenario and every test floor, under both rule sets,
with each scenario's own seed, into a folder; or compare two such folders. A refactor that
changes no behaviour leaves every file identical except the timing figures.

    .venv/bin/python benchmarks/states.py write DIR [--jobs 2] [--real-maps] [--only NAME ...]
    .venv/bin/python benchmarks/states.py compare DIR_A DIR_B

`compare` checks every file of DIR_B against its namesake in DIR_A; it drops the keys that
measure wall-clock time (they differ on every run) and prints one
line per file: identical, or the first keys that differ. Exit status 1 when any file differs.
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
FLOORS = ROOT / "tests" / "floors"
REAL_MAPS = ("gdc-3ne", "aws-hospital", "ipa-apartment", "aws-bookstore")


def _one(job: tuple[str, str, str]) -> tuple[bool, str]:
    """Write one state file; (False, why) for a run that failed, so the others still run."""
    import swarmphys

    src, rules, out = job
    try:
        result = swarmphys.run(src, rules=rules, state=Path(out) / f"{Path(src).stem}-{rules}.json")
    except Exception as exc:  # reported with the run's name; the exit status says so too
        return False, f"{Path(src).stem} {rules} FAILED: {type(exc).__name__}: {exc}"
    return True, f"{Path(src).stem} {rules} robots {result.metrics['robots']}"


def _timeless(obj: Any) -> Any:
    """The state without the figures that measure wall-clock time."""
    if isinstance(obj, dict):
        return {
            k: _timeless(v)
            for k, v in obj.items()
            if not (k.endswith("_time_s") or k.startswith("wall") or k.endswith("_s_per") or k == "timers")
        }
    if isinstance(obj, list):
        return [_timeless(v) for v in obj]
    return obj


def _diff(a: Any, b: Any, path: str = "") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            out += _diff(a.get(k), b.get(k), f"{path}.{k}")
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b, strict=True)) for d in _diff(x, y, f"{path}[{i}]")]
    return [] if a == b else [path or "."]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    w = sub.add_parser("write")
    w.add_argument("dir")
    w.add_argument("--jobs", type=int, default=2)
    w.add_argument("--real-maps", action="store_true")
    w.add_argument("--only", nargs="*", default=None, help="just these scenario names (or floor files)")
    c = sub.add_parser("compare")
    c.add_argument("a")
    c.add_argument("b")
    args = ap.parse_args()
    if args.cmd == "write":
        from swarmphys import bundled_scenarios

        Path(args.dir).mkdir(parents=True, exist_ok=True)
        names = [n for n in bundled_scenarios() if args.real_maps or n not in REAL_MAPS]
        names += [str(p) for p in sorted(FLOORS.glob("*.toml"))]
        if args.only is not None:
            names = [n for n in names if Path(n).stem in args.only or n in args.only]
        jobs = [(n, r, args.dir) for n in names for r in ("swarmphys", "thesis")]
        failed = 0
        with ProcessPoolExecutor(args.jobs) as ex:
            for ok, line in ex.map(_one, jobs):
                print(line, flush=True)
                failed += not ok
        if failed:
            print(f"{failed} of {len(jobs)} runs failed: their state files are missing", file=sys.stderr)
        return 1 if failed else 0
    bad = 0
    files = sorted(Path(args.b).glob("*.json"))
    for fb in files:
        fa = Path(args.a) / fb.name
        if not fa.exists():
            print(f"{fb.name}: missing in {args.a}")
            bad += 1
            continue
        d = _diff(_timeless(json.loads(fa.read_text())), _timeless(json.loads(fb.read_text())))
        print(f"{fa.name}: {'identical' if not d else 'DIFFERS at ' + ', '.join(d[:5])}")
        bad += bool(d)
    print(f"{bad} of {len(files)} differ")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
