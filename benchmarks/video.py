"""What a video costs and how long it is, before and after videos were fitted to a duration.

For each floor, in one run:

- **headless**: the run without frames (`swarmphys.run(scn)`);
- **before**: the video as `swarmphys run` wrote it with a fixed stride: a frame every 4 physics
  steps at 960 x 720, the final frame held 1 s (a Recorder fed by `run_coverage(every=4)`),
  and the caption's coverage computed as it was then, over the whole floor after every placed
  robot (every 25th from 500 robots on); today a CoverageTracker adds each robot's disc;
- **after**: today's default, `swarmphys.run(scn, video=...)`: a headless pass counts the
  physics steps, then the run is rendered with the stride that gives about 60 s of video,
  at the floor's aspect ratio and a size where a robot is visible, the end held 2 s.

A "before" that would take longer than `--before-budget` seconds is stopped there (its sink
raises StopRequested); its wall time and file size are then extrapolated from the share of
frames done (a lower bound: later frames hold more robots) and marked with ">=" and "~".

    .venv/bin/python benchmarks/video.py                   # hall-100x60 and the 300 x 200 floor
    .venv/bin/python benchmarks/video.py --floors hall-100x60 --before-budget 120
"""

from __future__ import annotations

import argparse
import datetime as _dt
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import imageio_ffmpeg

sys.path.insert(0, str(Path(__file__).resolve().parent))

from scale import FLOORS, Floor

import swarmphys
from swarmphys import load_scenario
from swarmphys.analysis.metrics import coverage_fraction
from swarmphys.phases.run import run_coverage
from swarmphys.render import Recorder, render_png
from swarmphys.render.plan import fit_size, frame_plan
from swarmphys.scenario.spec import Scenario
from swarmphys.snapshot import Snapshot, StopRequested

BEFORE_EVERY, BEFORE_SIZE, BEFORE_HOLD_S = 4, (960, 720), 1.0
FPS = 30.0


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def scenario(name: str) -> Scenario:
    """A bundled scenario, or 'WxH' for a floor of benchmarks/scale.py (300x200: ~3000 robots)."""
    if "x" in name and name.replace("x", "").replace(".", "").isdigit():
        w, h = (float(v) for v in name.split("x"))
        nominal = next((n for n, wh in FLOORS.items() if wh == (w, h)), 0)
        return Floor(nominal, w, h).scenario()
    return load_scenario(name)


def video_facts(path: Path) -> tuple[int, float, float]:
    """Frames, seconds and MB of an MP4 (frames and seconds as ffmpeg counts them)."""
    frames, secs = imageio_ffmpeg.count_frames_and_secs(str(path))
    return int(frames), float(secs), path.stat().st_size / 1e6


def old_caption_coverage(scn: Scenario, last: list[Snapshot]):
    """A progress callback that spends what the caption's coverage cost when it was recomputed:
    the whole floor's coverage_fraction (grid r_v / 8) whenever a robot was placed, every 25th
    robot from 500 on (its value is not used: the caption shows the tracker's)."""
    placed = [0]

    def progress(robots: int, fence: int) -> None:
        if robots != placed[0] and (robots < 500 or robots % 25 == 0) and last:
            coverage_fraction(scn, last[-1].positions, resolution=scn.robot.visibility / 8)
        placed[0] = robots

    return progress


def before(scn: Scenario, out: Path, budget: float, steps: int) -> dict:
    """The pre-issue-9 video path, stopped after `budget` seconds if it takes longer."""
    t0 = time.perf_counter()
    planned = steps // BEFORE_EVERY
    done = 0
    last: list[Snapshot] = []

    with Recorder(scn, out, fps=FPS, size=BEFORE_SIZE) as rec:

        def sink(s: Snapshot) -> None:
            nonlocal done
            if time.perf_counter() - t0 > budget:
                raise StopRequested
            rec(s)
            last[:] = [s]
            done += 1

        progress = old_caption_coverage(scn, last)
        result = run_coverage(scn, on_snapshot=sink, every=BEFORE_EVERY, progress=progress)
        rec.finish(result.final, hold=round(BEFORE_HOLD_S * FPS))
    render_png(scn, result.final, out.with_suffix(".png"), size=BEFORE_SIZE)
    wall = time.perf_counter() - t0
    _, _, mb = video_facts(out)
    hold = round(BEFORE_HOLD_S * FPS)
    cut = done < planned
    share = done / planned if cut else 1.0
    return {
        "size": f"{BEFORE_SIZE[0]}x{BEFORE_SIZE[1]}",
        "stride": BEFORE_EVERY,
        "frames": planned + hold,
        "seconds": (planned + hold) / FPS,
        "mb": mb / share if cut else mb,
        "wall": wall / share if cut else wall,
        "cut": cut,
        "note": f"stopped after {wall:.0f} s at {100 * share:.1f} % of its frames" if cut else "",
    }


def after(scn: Scenario, out: Path) -> dict:
    t0 = time.perf_counter()
    result = swarmphys.run(scn, video=out, fps=FPS)
    wall = time.perf_counter() - t0
    frames, secs, mb = video_facts(out)
    plan = frame_plan([result.metrics["physics_steps"]], fps=FPS)
    w, h = fit_size(scn)
    return {
        "size": f"{w}x{h}",
        "stride": plan.stride,
        "frames": frames,
        "seconds": secs,
        "mb": mb,
        "wall": wall,
        "cut": False,
        "note": "includes the headless pass that counts the steps",
    }


HEAD = (
    "| floor | robots | physics steps | video | frame size | a frame every | frames | video s | file MB | "
    "wall s | wall / headless | note |"
)


def row(label: str, m: dict, variant: str, v: dict | None, headless: float) -> str:
    if v is None:
        return (
            f"| {label} | {m['robots']} | {m['physics_steps']} | none (headless) | | | | | | "
            f"{headless:.2f} | 1.0x | |"
        )
    ge, approx = (">= ", "~") if v["cut"] else ("", "")
    return (
        f"| {label} | {m['robots']} | {m['physics_steps']} | {variant} | {v['size']} | {v['stride']} | "
        f"{v['frames']} | {v['seconds']:.1f} | {approx}{v['mb']:.1f} | {ge}{v['wall']:.1f} | "
        f"{ge}{v['wall'] / headless:.0f}x | {v['note']} |"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--floors", default="hall-100x60,300x200", help="bundled names or WxH floors of scale.py")
    ap.add_argument(
        "--before-budget", type=float, default=600.0, help="stop a 'before' video after S seconds"
    )
    a = ap.parse_args()
    rows = []
    t_all = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="swarmphys-video-") as tmp:
        for name in (n.strip() for n in a.floors.split(",") if n.strip()):
            scn = scenario(name)
            log(f"[video] {name}: headless ...")
            t0 = time.perf_counter()
            m = swarmphys.run(scn).metrics
            headless = time.perf_counter() - t0
            log(f"[video] {name}: {m['robots']} robots, {headless:.1f} s; before ...")
            b = before(scn, Path(tmp) / f"{scn.name}-before.mp4", a.before_budget, m["physics_steps"])
            log(f"[video] {name}: before {b['wall']:.1f} s{' (extrapolated)' if b['cut'] else ''}; after ...")
            f = after(scn, Path(tmp) / f"{scn.name}-after.mp4")
            log(f"[video] {name}: after {f['wall']:.1f} s")
            rows += [
                row(name, m, "", None, headless),
                row(name, m, "before (every 4 steps)", b, headless),
                row(name, m, "after (default: ~60 s)", f, headless),
            ]
    print(
        f"Machine: {os.cpu_count()} cores ({platform.machine()}, {platform.system()}), "
        f"Python {platform.python_version()}; {_dt.date.today().isoformat()}; "
        f"{time.perf_counter() - t_all:.0f} s in all\n"
    )
    print(HEAD)
    print("|" + "---|" * (HEAD.count("|") - 1))
    print("\n".join(rows))


if __name__ == "__main__":
    main()
