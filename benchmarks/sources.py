"""Base stations that work at the same time (8.1.5, 9.4): deployment steps with one, two and
four sources. Prints Markdown tables:

1. the thesis's S_3 experiment (Figs. 9.10, 9.11; 86 steps with one base at (1, 2), 52 with two
   at (1, 2) and (1, 10); r_v = 4, phi = r_v / 5, p_rim = 0.9), both rule sets, the same seeds,
   two bases under both source protocols ("closest", 8.1.5; "share") and one at a time;
2. a large symmetric floor (hall-100x60) with k = 1, 2, 4 sources under both protocols, and the
   hexagonality of the junction where the networks meet, before and after relaxing it.

Runs with several bases also measure, from ground truth, how close the bodies of two
expansions of one step came (`drive_gap_min`: whole test-drive footprints, timing ignored;
`push_gap_min`: robots of two pushes at one instant; in units of the gap centre distance - 2R,
negative: they could have touched).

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


PROTOCOLS = ("closest", "share")


def one(job: tuple) -> tuple:
    name, bases, rules, seed, extra = job
    return job, metrics(scenario(name, bases, rules=rules, seed=seed, **dict(extra)), footprints=True)


def _gap(ms: list[dict], key: str) -> str:
    gaps = [m[key] for m in ms if m.get(key) is not None]
    return f"{min(gaps):.2f}" if gaps else ""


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
        "two bases, closest": (S3_TWO, (("source_protocol", "closest"),)),
        "two bases, share": (S3_TWO, (("source_protocol", "share"),)),
        "two bases, one at a time": (S3_TWO, (("parallel_bases", False),)),
    }
    jobs = [("s3", tuple(b), r, s, e) for r in ("swarmphys", "thesis") for b, e in s3.values() for s in seeds]
    hall = [(k, p) for k in HALL for p in (PROTOCOLS if k > 1 else ("closest",))]
    jobs += [
        ("hall-100x60", tuple(HALL[k]), r, 1, (("source_protocol", p),))
        for r in ("swarmphys", "thesis")
        for k, p in hall
    ]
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
                    f"{_mean(ms, 'first_drives'):.1f}",
                    f"{_mean(ms, 'second_chance_steps'):.1f}",
                    f"{_mean(ms, 'second_chance_drives'):.1f}",
                    " ".join(str(m["placement_rounds"]) for m in ms),
                    f"{_mean(ms, 'robots'):.1f}",
                    f"{_mean(ms, 'removed'):.1f}",
                    " ".join(f"{m['coverage_fraction']:.3f}" for m in ms),
                    f"{sum(m['complete'] for m in ms)}/{len(ms)}",
                    " ".join(str(m.get("shared_steps", "")) for m in ms).strip(),
                    _gap(ms, "drive_gap_min"),
                    _gap(ms, "push_gap_min"),
                    " ".join(str(m.get("retracted", "")) for m in ms).strip(),
                )
            )
    print(f"S_3, seeds {list(seeds)} (thesis: 86 steps with one base, 52 with two: 0.60)\n")
    header = ["rules", "sources", "steps per seed", "steps mean", "vs one base", "first drives"]
    header += ["second-chance steps", "second-chance drives", "placing steps per seed"]
    header += ["robots", "removed", "coverage per seed", "complete", "shared steps per seed"]
    print(table([*header, "drive gap min", "push gap min", "retracted per seed"], rows))
    rows = []
    for rules in ("swarmphys", "thesis"):
        ref = done[("hall-100x60", tuple(HALL[1]), rules, 1, (("source_protocol", "closest"),))]["steps"]
        for k, protocol in hall:
            m = done[("hall-100x60", tuple(HALL[k]), rules, 1, (("source_protocol", protocol),))]
            rows.append(
                (
                    rules,
                    k,
                    protocol if k > 1 else "",
                    m["steps"],
                    f"{m['steps'] / ref:.3f}",
                    f"{1 / k:.3f}",
                    m["placement_rounds"],
                    m["robots"],
                    f"{m['coverage_fraction']:.4f}",
                    m.get("junction_robots", ""),
                    m.get("junction_hexagonality_before", ""),
                    m.get("junction_hexagonality_after", ""),
                    m.get("shared_steps", ""),
                    _gap([m], "drive_gap_min"),
                    _gap([m], "push_gap_min"),
                )
            )
    print("\nhall-100x60 (r_v = 5, R = 0.25), seed 1, k sources placed symmetrically\n")
    header = ["rules", "k", "protocol", "steps", "vs k = 1", "1/k", "placing steps", "robots", "coverage"]
    header += ["junction robots", "junction hexagonality before", "after", "shared steps"]
    print(table([*header, "drive gap min", "push gap min"], rows))


if __name__ == "__main__":
    main()
