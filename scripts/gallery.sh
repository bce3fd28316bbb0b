#!/usr/bin/env bash
# Re-render the pictures the README and docs/ show (small GIFs, and a few final PNGs) into render/:
#   bash scripts/gallery.sh
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$HERE/setup.sh"
SW="$ROOT/.venv/bin/swarmphys"
cd "$ROOT/render"
# scenario                           output                   options
"$SW" run rect-25x20                 --out rect-25x20.gif        --every 6  --fps 15 --quiet
"$SW" run rect-25x20 --rules thesis  --out rect-25x20-thesis.gif --every 6  --fps 15 --quiet
"$SW" run sim_006                    --out sim_006.gif           --every 24 --fps 15 --quiet
"$SW" run ../tests/floors/pillars.toml --out pillars.gif         --every 16 --fps 15 --quiet
"$SW" run sb                         --out sb.gif                --every 40 --fps 15 --quiet || true  # narrow passages
# real buildings (ROS maps): an apartment and an office floor (corridors followed, rooms behind
# doors entered; the final PNG hatches what was missed); every run also writes
# <name>-voronoi.png, the Voronoi partition of its network
"$SW" run ipa-apartment --out ipa-apartment.gif --duration 12 --fps 10 --size 480x360 --quiet || true
"$SW" run gdc-3ne       --out gdc-3ne.gif       --duration 11 --fps 10 --size 560x360 --quiet || true
"$ROOT/.venv/bin/python" "$HERE/dispatch_gif.py" event-pillar event-pillar.gif   # the dispatch phase (Fig. 10.5)
"$ROOT/.venv/bin/python" "$HERE/dispatch_gif.py" event-25x20 event-25x20.gif     # Figs. 10.1-10.4
"$SW" run s3                         --out s3-two-bases.gif      --every 6  --fps 15 --quiet  # two sources at once
"$SW" run rect-25x20 --p-failure 0.33 --seed 2 --out rect-25x20-failures.gif --every 6 --fps 15 --quiet
"$SW" run rect-25x20 --rules thesis --p-failure 0.1 --out rect-25x20-thesis-dynamics.gif --every 6 --fps 15 --quiet
# keep only the pictures the README and docs/ show (every run also writes a final PNG and a
# Voronoi PNG beside its video)
rm -f gdc-3ne.png gdc-3ne-voronoi.png ipa-apartment-voronoi.png pillars.png rect-25x20.png \
  rect-25x20-voronoi.png rect-25x20-thesis.png rect-25x20-thesis-voronoi.png sim_006.png \
  sim_006-voronoi.png sb.png sb-voronoi.png s3-two-bases.png s3-two-bases-voronoi.png \
  rect-25x20-failures.png rect-25x20-failures-voronoi.png rect-25x20-thesis-dynamics.png \
  rect-25x20-thesis-dynamics-voronoi.png
