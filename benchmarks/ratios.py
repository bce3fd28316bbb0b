"""Robots at the end / area bound for every shipped scenario (and the unseen test floors),
under both rule sets. Prints a Markdown table.

    .venv/bin/python benchmarks/ratios.py [--floors] [--real-maps] [--jobs 2] [--rules both|swarmphys|thesis]
                                          [--set KEY=VALUE ...] [names...]

The bundled real-building maps are left out unless --real-maps is given (benchmarks/real_maps.py
measures them, with cycle limits). --set overrides a [coverage] key for every run (a TOML value),
e.g. `--set p_rim=0 --set parallel_bases=false` runs with redundancy removal and parallel bases
(on by default) switched off.
"""

from __future__ import annotations

import argparse
import sys
import tomllib
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from swarmphys import load_scenario, run_coverage
from swarmphys.scenario import bundled_scenarios

FLOORS = Path(__file__).resolve().parent.parent / "tests" / "floors"
REAL_MAPS = ("gdc-3ne", "aws-hospital", "ipa-apartment", "aws-bookstore")  # see scenarios/README.md


def one(job: tuple[str, str, dict]) -> tuple[str, str, dict]:
    src, rules, extra = job
    scn = load_scenario(src, rules=rules, **extra)
    m = run_coverage(scn).metrics
    return scn.name, rules, m


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("names", nargs="*")
    ap.add_argument("--floors", action="store_true", help="also the unseen floors of tests/floors")
    ap.add_argument("--real-maps", action="store_true", help="also the bundled real-building maps")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--rules", choices=("both", "swarmphys", "thesis"), default="both")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a [coverage] override")
    a = ap.parse_args()
    extra = {k: tomllib.loads(f"v = {v}")["v"] for k, v in (kv.split("=", 1) for kv in a.set)}
    sources = a.names or [n for n in bundled_scenarios() if a.real_maps or n not in REAL_MAPS]
    if a.floors:
        sources += [str(p) for p in sorted(FLOORS.glob("*.toml"))]
    rules = ("swarmphys", "thesis") if a.rules == "both" else (a.rules,)
    jobs = [(s, r, extra) for s in sources for r in rules]
    print(
        "| scenario | rules | complete | robots | area bound | ratio | coverage | cycles "
        "| physics steps | wall s |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    with ProcessPoolExecutor(a.jobs) as ex:
        for name, rules, m in ex.map(one, jobs):
            print(
                f"| {name} | {rules} | {'yes' if m['complete'] else 'NO'} | {m['robots']} | "
                f"{m['bound_area']} | {m['ratio']:.3f} | {m['coverage_fraction']:.4f} | {m['steps']} | "
                f"{m['physics_steps']} | {m['wall_time_s']:.2f} |",
                flush=True,
            )
    sys.stdout.flush()


if __name__ == "__main__":
    main()
