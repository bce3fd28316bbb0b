"""Adversarial runs: commands a new user might try, each run as a real process. Every one must
end within a few minutes with an exit status and a last line that are true. Prints a table.

    .venv/bin/python benchmarks/adversarial.py [--timeout 600] [--only NAME ...]

Each case runs `python -m swarmphys ...` in a temporary folder (the odd-file cases write their
file there first); "Ctrl-C" sends SIGINT three seconds after the video has begun.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DEG = 0.017453292519943295  # one degree in radians

# name -> (arguments after `swarmphys`, files to write first)
CASES: dict[str, tuple[list[str], dict[str, str]]] = {
    "p_failure 1.0": (["run", "--p-failure", "1.0", "--no-video"], {}),
    "radius 2.4": (["run", "--radius", "2.4", "--no-video"], {}),
    "bearing noise 0.3 rad (17 deg)": (["run", "--bearing-noise", "0.3", "--no-video"], {}),
    "bearing noise 10 deg": (["run", "--bearing-noise", f"{10 * DEG:.6f}", "--no-video"], {}),
    "bearing noise 30 deg": (["run", "--bearing-noise", f"{30 * DEG:.6f}", "--no-video"], {}),
    "p_failure 0.9": (["run", "--p-failure", "0.9", "--no-video"], {}),
    "placement noise 3": (["run", "--placement-noise", "3", "--no-video"], {}),
    "Ctrl-C with --out and --state": (["run", "--out", "v.mp4", "--state", "s.json"], {}),
    "map YAML without its image": (
        ["run", "m.yaml", "--no-video"],
        {"m.yaml": "image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"},
    ),
    "map YAML that is not YAML": (["run", "m.yaml", "--no-video"], {"m.yaml": "image: [unclosed\n"}),
    "empty scenario file": (["run", "e.toml", "--no-video"], {"e.toml": ""}),
    "base station outside the floor": (
        ["run", "b.toml", "--no-video"],
        {
            "b.toml": 'name = "b"\nboundary = [[0,0],[10,0],[10,8],[0,8]]\nbase_stations = [[20, 4]]\n'
            "[robot]\nradius = 0.2\nvisibility = 3.0\n"
        },
    ),
}


def run_case(name: str, timeout: float) -> tuple[float, int | str, str]:
    args, files = CASES[name]
    with tempfile.TemporaryDirectory() as d:
        for fname, text in files.items():
            Path(d, fname).write_text(text)
        env = {**os.environ, "SDL_VIDEODRIVER": "dummy"}
        t0 = time.perf_counter()
        proc = subprocess.Popen(
            [sys.executable, "-m", "swarmphys", *args],
            cwd=d,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        if name.startswith("Ctrl-C"):
            deadline = time.monotonic() + 120
            while not any(Path(d).glob("v.*")) and time.monotonic() < deadline:
                time.sleep(0.2)
            time.sleep(3.0)
            proc.send_signal(signal.SIGINT)
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, err = proc.communicate()
            return time.perf_counter() - t0, "timeout", ""
        wall = time.perf_counter() - t0
        # the summary line (stdout) when there is one, else the last message on stderr
        said = [ln for ln in out.splitlines() if ln.strip()] or [
            ln for ln in err.replace("\r", "\n").splitlines() if ln.strip() and not ln.startswith("coverage:")
        ]
        last = said[-1] if said else ""
        if name.startswith("Ctrl-C"):
            kept = [p.name for p in sorted(Path(d).iterdir())]
            last += f"  [files: {', '.join(kept)}]"
        return wall, proc.returncode, last


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--only", nargs="*", default=None)
    a = ap.parse_args()
    names = [n for n in CASES if a.only is None or n in a.only]
    print("| case | wall s | exit | last line |")
    print("|---|---|---|---|")
    for name in names:
        wall, rc, last = run_case(name, a.timeout)
        text = last.replace("|", "\\|")
        print(f"| {name} | {wall:.1f} | {rc} | {text} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
