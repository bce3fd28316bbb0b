"""A GIF of a scenario's dispatch phase: the covered network held for a moment, then every
physics step or two of the cars (the CLI's video has the whole run; this one is for the README and docs).

    .venv/bin/python scripts/dispatch_gif.py event-pillar render/event-pillar.gif [--every 2] [--fps 15]
"""

from __future__ import annotations

import argparse
import os
import sys

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

from swarmphys import load_scenario, run_coverage
from swarmphys.render import Recorder
from swarmphys.snapshot import Snapshot


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("out")
    ap.add_argument("--every", type=int, default=2, help="a frame every K physics steps of the dispatch")
    ap.add_argument("--fps", type=float, default=15.0)
    a = ap.parse_args()
    scn = load_scenario(a.scenario)
    frames: list[Snapshot] = []
    result = run_coverage(scn, on_snapshot=frames.append, every=a.every)
    dispatch = [f for f in frames if f.dispatch is not None]
    with Recorder(scn, a.out, fps=a.fps, size=(800, 640)) as rec:
        for _ in range(int(a.fps)):  # the covered network, a second
            rec(result.final)
        for f in dispatch:
            rec(f)
        rec.finish(result.last, hold=int(2 * a.fps))
    print(f"wrote {a.out}: {len(dispatch)} dispatch frames", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
