"""Base stations that work at the same time (8.1.5, 9.4): deployment steps with one, two and
four sources. Prints Markdown tables:

1. the thesis's S_3 experiment (Figs. 9.10, 9.11; 86 steps with one base at (1, 2), 52 with two
   at (1, 2) and (1, 10); r_v = 4, phi = r_v / 5, p_rim = 0.9), both rule sets, the same seeds;
2. a large symmetric floor (hall-100x60) with k = 1, 2, 4 sources, and the hexagonality of the
   junction where the networks meet, before and after relaxing it.

    .venv/bin/python benchmarks/sources.py [--seeds 3] [--jobs 2]
"""

from __future__ import annotations

import argparse
import statistics
import sys

from _common import metrics, pool_map, scenario, table

S3_ONE = [(1.0, 2.0)]
S3_TWO = [(1.0, 2.0), (1.0, 10.0)]
HALL = {
    1: [(50.0, 30.0)],
    2: [(25.0, 30.0), (75.0, 30.0)],
    4: [(25.0, 15.0), (75.0, 15.0), (25.0, 45.0), (75.0, 45.0)],
}


def one(job: tuple) -> tuple:
    name, bases, rules, seed, extra = job
    return job, metrics(scenario(name, bases, rules=rules, seed=seed, **dict(extra)))


def _mean(ms: list[dict], key: str) -> float:
    return (
        statistics.mean(m[key] for m in ms if m.get(key) is not None)
        if any(m.get(key) is not None for m in ms)
        else float("nan")
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    seeds = range(1, a.seeds + 1)
    s3 = {
        "one base (1, 2)": (S3_ONE, ()),
        "two bases, in parallel": (S3_TWO, ()),
        "two bases, one at a time": (S3_TWO, (("parallel_bases", False),)),
    }
    jobs = [("s3", tuple(b), r, s, e) for r in ("swarmphys", "thesis") for b, e in s3.values() for s in seeds]
    jobs += [("hall-100x60", tuple(b), r, 1, ()) for r in ("swarmphys", "thesis") for b in HALL.values()]
    print(f"[sources] {len(jobs)} runs", file=sys.stderr)
    done = dict(pool_map(one, jobs, a.jobs))
    rows = []
    for rules in ("swarmphys", "thesis"):
        ref = None
        for label, (bases, extra) in s3.items():
            ms = [done[("s3", tuple(bases), rules, s, extra)] for s in seeds]
            steps = _mean(ms, "steps")
            ref = ref or steps
            rows.append(
                (
                    rules,
                    label,
                    " ".join(str(m["steps"]) for m in ms),
                    f"{steps:.1f}",
                    f"{steps / ref:.2f}",
                    " ".join(str(m["placement_rounds"]) for m in ms),
                    f"{_mean(ms, 'robots'):.1f}",
                    f"{_mean(ms, 'removed'):.1f}",
                    f"{_mean(ms, 'coverage_fraction'):.4f}",
                    f"{sum(m['complete'] for m in ms)}/{len(ms)}",
                )
            )
    print(f"S_3, seeds {list(seeds)} (thesis: 86 steps with one base, 52 with two: 0.60)\n")
    header = ["rules", "sources", "steps per seed", "steps mean", "vs one base", "placing steps per seed"]
    print(table([*header, "robots", "removed", "coverage", "complete"], rows))
    rows = []
    for rules in ("swarmphys", "thesis"):
        ref = done[("hall-100x60", tuple(HALL[1]), rules, 1, ())]["steps"]
        for k, bases in HALL.items():
            m = done[("hall-100x60", tuple(bases), rules, 1, ())]
            rows.append(
                (
                    rules,
                    k,
                    m["steps"],
                    f"{m['steps'] / ref:.3f}",
                    f"{1 / k:.3f}",
                    m["placement_rounds"],
                    m["robots"],
                    f"{m['coverage_fraction']:.4f}",
                    m.get("junction_robots", ""),
                    m.get("junction_hexagonality_before", ""),
                    m.get("junction_hexagonality_after", ""),
                )
            )
    print("\nhall-100x60 (r_v = 5, R = 0.25), seed 1, k sources placed symmetrically\n")
    header = ["rules", "k", "steps", "vs k = 1", "1/k", "placing steps", "robots", "coverage"]
    print(table([*header, "junction robots", "junction hexagonality before", "after"], rows))


if __name__ == "__main__":
    main()
