"""The homing motion (bearing-only visual homing, 7.2.2 closed) against the ideal stand-in, on the
same floors and seeds. Prints Markdown tables.

    .venv/bin/python benchmarks/homing.py [--jobs 1] [--rules swarmphys] [names...]   # ideal vs homing
    .venv/bin/python benchmarks/homing.py --noise [--seeds 3] [names...]              # homing under noise

The first table runs the floors of the ratio table (every bundled scenario but the real maps, and
tests/floors), two real maps (ipa-apartment, gdc-3ne) and S_3 with its two base stations, each
with its own seed, in both motions. `placement error` is the mean distance, ground truth, from
where each homing placement ended to where the ideal controller would have put it (a push
mover: the place its predecessor left; a test drive that arrived: the drive's goal point); the
ideal's is 0 by that definition. `--noise` runs the homing motion under bearing noise of 1, 3
and 5 degrees and odometry drift of 1 and 5 %, seeds 1..N, beside the ideal motion with the
injected placement noise of the robustness table (r_p = 0.01 and 0.05 r_v), whose error from
the planned goal has mean r_p sqrt(pi / 2).
"""

from __future__ import annotations

import argparse
import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from swarmphys import load_scenario, run_coverage
from swarmphys.scenario import bundled_scenarios

FLOORS = Path(__file__).resolve().parent.parent / "tests" / "floors"
REAL_MAPS = ("gdc-3ne", "aws-hospital", "ipa-apartment", "aws-bookstore")
TWO_REAL = ("ipa-apartment", "gdc-3ne")
NOISE_FLOORS = ("rect-25x20", "s3", "sb", "sim_001")


def one(job: tuple[str, dict[str, Any]]) -> tuple[str, dict[str, Any], dict[str, Any]]:
    src, extra = job
    scn = load_scenario(src, **extra)
    return scn.name, extra, run_coverage(scn).metrics


def row(name: str, extra: dict[str, Any], m: dict[str, Any], label: str) -> str:
    err = m.get("placement_error_mean", 0.0)
    return (
        f"| {name} | {label} | {'yes' if m['complete'] else 'NO'} | {m['coverage_fraction']:.4f} | "
        f"{m['robots']} | {m['steps']} | {m['physics_steps']} | {m['wall_time_s']:.1f} | {err:.4f} |"
    )


HEADER = (
    "| scenario | motion | complete | coverage | robots | steps | physics steps | wall s | "
    "placement error |\n|---|---|---|---|---|---|---|---|---|"
)


def compare(names: list[str], rules: str, jobs: int) -> None:
    srcs = names or [n for n in bundled_scenarios() if n not in REAL_MAPS and not n.startswith("event")]
    if not names:
        srcs += [str(p) for p in sorted(FLOORS.glob("*.toml"))] + list(TWO_REAL)
    work = [(s, {"rules": rules, "motion": mo}) for s in srcs for mo in ("ideal", "homing")]
    print(HEADER)
    got: dict[str, dict[str, dict[str, Any]]] = {}
    with ProcessPoolExecutor(jobs) as ex:
        for name, extra, m in ex.map(one, work):
            print(row(name, extra, m, extra["motion"]), flush=True)
            got.setdefault(name, {})[extra["motion"]] = m
    print()
    print(
        "| scenario | homing complete where ideal is | robots homing / ideal | physics steps homing / ideal |"
    )
    print("|---|---|---|---|")
    for name, ms in got.items():
        i, h = ms["ideal"], ms["homing"]
        ok = "yes" if h["complete"] or not i["complete"] else "NO"
        ratio = h["physics_steps"] / i["physics_steps"]
        print(f"| {name} | {ok} | {h['robots'] / i['robots']:.3f} | {ratio:.2f} |")


NOISES: list[tuple[str, dict[str, Any]]] = [
    ("homing, no noise", {"motion": "homing"}),
    *[
        (f"homing, bearing noise {d} deg", {"motion": "homing", "bearing_noise": math.radians(d)})
        for d in (1, 3, 5)
    ],
    *[(f"homing, odometry drift {p} %", {"motion": "homing", "odometry_drift": p / 100}) for p in (1, 5)],
]


def noise(names: list[str], seeds: int, jobs: int) -> None:
    srcs = names or list(NOISE_FLOORS)
    work: list[tuple[str, dict[str, Any]]] = []
    labels: list[str] = []
    for s in srcs:
        rv = load_scenario(s).robot.visibility
        cases = [*NOISES] + [
            (f"ideal, placement noise {f} r_v", {"motion": "ideal", "placement_noise": f * rv})
            for f in (0.01, 0.05)
        ]
        for label, extra in cases:
            for seed in range(1, seeds + 1):
                work.append((s, {**extra, "seed": seed}))
                labels.append(label)
    print(
        "| scenario | case | complete | coverage mean | coverage min | robots | physics steps | "
        "placement error (R) |\n|---|---|---|---|---|---|---|---|"
    )
    rows: dict[tuple[str, str], list[dict[str, Any]]] = {}
    with ProcessPoolExecutor(jobs) as ex:
        for label, (name, extra, m) in zip(labels, ex.map(one, work), strict=True):
            rows.setdefault((name, label), []).append({**m, "_extra": extra})
            if len(rows[(name, label)]) == seeds:
                ms = rows[(name, label)]
                radius = load_scenario(name).robot.radius
                if extra["motion"] == "ideal":
                    err = extra["placement_noise"] * math.sqrt(math.pi / 2) / radius
                    err_s = f"{err:.3f} (injected)"
                else:
                    err_s = f"{sum(x['placement_error_mean'] for x in ms) / len(ms) / radius:.3f}"
                cov = [x["coverage_fraction"] for x in ms]
                print(
                    f"| {name} | {label} | {sum(x['complete'] for x in ms)}/{len(ms)} | "
                    f"{sum(cov) / len(cov):.4f} | {min(cov):.4f} | "
                    f"{sum(x['robots'] for x in ms) / len(ms):.1f} | "
                    f"{sum(x['physics_steps'] for x in ms) / len(ms):.0f} | {err_s} |",
                    flush=True,
                )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("names", nargs="*")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--rules", choices=("swarmphys", "thesis"), default="swarmphys")
    ap.add_argument(
        "--noise", action="store_true", help="the homing motion under bearing noise and odometry drift"
    )
    ap.add_argument("--seeds", type=int, default=3)
    a = ap.parse_args()
    if a.noise:
        noise(a.names, a.seeds, a.jobs)
    else:
        compare(a.names, a.rules, a.jobs)


if __name__ == "__main__":
    main()
