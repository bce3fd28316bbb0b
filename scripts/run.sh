#!/usr/bin/env bash
# Set up (first time) and run coverage of the default scenario to a video:
#   bash scripts/run.sh                 -> rect-25x20.mp4, rect-25x20.png, rect-25x20.json
#   bash scripts/run.sh sb --out sb.gif -> any `swarmphys run` arguments
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
if [ "$#" -eq 0 ]; then
  set -- --state rect-25x20.json
fi
exec "$ROOT/.venv/bin/swarmphys" run "$@"
