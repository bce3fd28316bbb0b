"""Controller benchmark (thesis Figs. 8.15 / 8.16): the rough law of A.2 against the heuristic law
of 7.6.2 on a grid of start headings x target bearings x distances, with no walls.

    .venv/bin/python benchmarks/controller.py [--png render/controller.png] [--time-limit 60]

Prints a Markdown table per law (share reached within tolerance and time limit, mean time and
path length) and writes a PNG of trajectories like Fig. 8.16. The car is the dispatch's car
(R = 0.25: L = 1.5 R, v_FOR = 4 R/s, v_BACK = 2 R/s, gamma_max = 40 deg, 120 deg/s).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from swarmphys.bodies.car import CarState, FrontWheeledCar
from swarmphys.control.car_kinematic import KinematicDrive, drive_to
from swarmphys.control.car_law import LawParams

HEADINGS, BEARINGS = 16, 8
LAWS = ("rough", "heuristic")


def grid(model: FrontWheeledCar, params: LawParams, distances: list[float], limit: float) -> dict:
    """(law, distance, heading index, bearing index) -> KinematicDrive."""
    out = {}
    for law in LAWS:
        for d in distances:
            for i in range(HEADINGS):
                for j in range(BEARINGS):
                    theta0, b = 2 * math.pi * i / HEADINGS, 2 * math.pi * j / BEARINGS
                    target = (d * math.cos(b), d * math.sin(b))
                    out[(law, d, i, j)] = drive_to(
                        model, law, params, CarState(0, 0, theta0), target, time_limit=limit
                    )
    return out


def _row(name: str, drives: list[KinematicDrive], common: list[KinematicDrive]) -> str:
    ok = [r for r in drives if r.reached]
    share = 100.0 * len(ok) / len(drives)
    t = np.mean([r.time for r in ok]) if ok else math.nan
    length = np.mean([r.length for r in ok]) if ok else math.nan
    tc = np.mean([r.time for r in common]) if common else math.nan
    lc = np.mean([r.length for r in common]) if common else math.nan
    worst = max((r.time for r in ok), default=math.nan)
    back = 100.0 * sum(r.reversed for r in ok) / max(1, len(ok))
    return (
        f"| {name} | {len(drives)} | {share:.1f} % | {t:.2f} | {length:.2f} | {tc:.2f} | {lc:.2f} "
        f"| {worst:.2f} | {back:.0f} % |"
    )


def table(res: dict, distances: list[float]) -> str:
    lines = [
        "| law, distance | drives | reached | mean time s | mean path | mean time s (both reach) "
        "| mean path (both reach) | worst time s | reached backing up |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    keys = [(d, i, j) for d in distances for i in range(HEADINGS) for j in range(BEARINGS)]
    both = [k for k in keys if all(res[(law, *k)].reached for law in LAWS)]
    for law in LAWS:
        for d in [*distances, None]:
            sel = [k for k in keys if d is None or k[0] == d]
            name = f"{law}, {'all' if d is None else f'd = {d:g}'}"
            drives = [res[(law, *k)] for k in sel]
            common = [res[(law, *k)] for k in both if d is None or k[0] == d]
            lines.append(_row(name, drives, common))
    return "\n".join(lines)


def plot(res: dict, distances: list[float], path: Path, model: FrontWheeledCar) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(distances), figsize=(4.2 * len(distances), 8.4))
    bearing = 1  # 45 degrees: every start heading toward one target per panel
    for row, law in enumerate(LAWS):
        for col, d in enumerate(distances):
            ax = axes[row][col]
            target = (
                d * math.cos(2 * math.pi * bearing / BEARINGS),
                d * math.sin(2 * math.pi * bearing / BEARINGS),
            )
            for i in range(HEADINGS):
                r = res[(law, d, i, bearing)]
                p = r.path
                ax.plot(p[:, 0], p[:, 1], lw=0.9, color="tab:green" if r.reached else "tab:red", alpha=0.85)
                ax.plot(
                    p[0, 0] + [0, 0.35 * math.cos(p[0, 2])],
                    p[0, 1] + [0, 0.35 * math.sin(p[0, 2])],
                    color="k",
                    lw=0.6,
                )
            ax.add_patch(plt.Circle(target, model.wheelbase, fill=False, color="tab:blue"))
            ax.plot(*target, "o", color="tab:blue", ms=4)
            ax.plot(0, 0, "ko", ms=3)
            reached = sum(res[(law, d, i, bearing)].reached for i in range(HEADINGS))
            ax.set_title(f"{law}: d = {d:g}, {reached}/{HEADINGS} reached", fontsize=10)
            ax.set_aspect("equal")
            span = max(2.5 * d, 3.0)
            ax.set_xlim(-span / 1.6, span / 1.6 + d * 0.7)
            ax.set_ylim(-span / 1.6, span / 1.6 + d * 0.7)
    fig.suptitle(
        "A car from 16 start headings (black ticks) to a target at 45 deg (blue: tolerance L); "
        "green reached, red not (Figs. 8.15 / 8.16)",
        fontsize=10,
    )
    fig.tight_layout()
    tmp = path.with_name(path.stem + ".part.png")
    fig.savefig(tmp, dpi=90)
    tmp.replace(path)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--radius", type=float, default=0.25, help="robot radius R (the car scales with it)")
    ap.add_argument("--distances", default="1.5,4,10", help="target distances (default 6 R, 16 R, 40 R)")
    ap.add_argument("--time-limit", type=float, default=60.0, help="simulated seconds per drive")
    ap.add_argument("--png", default="render/controller.png", help="trajectory figure ('' for none)")
    a = ap.parse_args()
    model = FrontWheeledCar.for_robot(a.radius)
    params = LawParams(model.wheelbase, model.max_speed, model.max_reverse)
    distances = [float(x) for x in a.distances.split(",")]
    t0 = time.perf_counter()
    res = grid(model, params, distances, a.time_limit)
    print(
        f"{HEADINGS} start headings x {BEARINGS} target bearings x {len(distances)} distances, "
        f"tolerance L = {model.wheelbase:g}, time limit {a.time_limit:g} s, dt = 1/30 s "
        f"({time.perf_counter() - t0:.1f} s of compute)\n",
        file=sys.stderr,
    )
    print(table(res, distances))
    if a.png:
        plot(res, distances, Path(a.png), model)
        print(f"\nwrote {a.png}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
