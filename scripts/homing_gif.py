"""A GIF of pushes under the homing motion beside the ideal one, same scenario and seed: the frames
of a window of deployment steps of each run, side by side (left ideal, right homing).

    .venv/bin/python scripts/homing_gif.py rect-25x20 render/homing-push.gif [--cycles 60:70] [--every 3]
"""

from __future__ import annotations

import argparse
import os
import sys

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

import imageio.v3 as iio
import numpy as np

from swarmphys import load_scenario, run_coverage
from swarmphys.render._pg import pygame_module
from swarmphys.render.draw import FrameRenderer
from swarmphys.snapshot import Snapshot


def frames_of(
    name: str, motion: str, lo: int, hi: int, every: int, size: tuple[int, int]
) -> list[np.ndarray]:
    scn = load_scenario(name, motion=motion)
    shots: list[Snapshot] = []
    run_coverage(scn, on_snapshot=lambda s: shots.append(s) if lo <= s.cycle <= hi else None, every=every)
    renderer = FrameRenderer(scn, size=size)
    pg = pygame_module()
    out = []
    for s in shots:
        surf = renderer.render(s)
        font = pg.font.SysFont(None, 28)
        surf.blit(
            font.render(f"{motion}: cycle {s.cycle}, step {s.step}", True, (0, 0, 0)), (150, size[1] - 24)
        )
        out.append(np.transpose(pg.surfarray.array3d(surf), (1, 0, 2)))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("out")
    ap.add_argument("--cycles", default="60:70", help="the window of deployment steps, LO:HI")
    ap.add_argument("--every", type=int, default=3, help="a frame every K physics steps")
    ap.add_argument("--fps", type=float, default=15.0)
    a = ap.parse_args()
    lo, hi = (int(x) for x in a.cycles.split(":"))
    size = (480, 400)
    left = frames_of(a.scenario, "ideal", lo, hi, a.every, size)
    right = frames_of(a.scenario, "homing", lo, hi, a.every, size)
    n = max(len(left), len(right))
    pad = [*left, *[left[-1]] * (n - len(left))], [*right, *[right[-1]] * (n - len(right))]
    gap = np.full((left[0].shape[0], 8, 3), 255, dtype=np.uint8)
    frames = [np.hstack([x, gap, y]) for x, y in zip(*pad, strict=True)]
    frames += [frames[-1]] * int(2 * a.fps)
    iio.imwrite(a.out, np.stack(frames), plugin="pillow", duration=1000 / a.fps, loop=0)
    print(f"wrote {a.out}: {n} frames (ideal {len(left)}, homing {len(right)})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
