#!/usr/bin/env bash
# Re-take render/window.png, the docs' screenshot of the live window: hall-100x60 under
# Xvfb, paused part-way through coverage (needs Debian's xvfb, xdotool and imagemagick).
#   bash scripts/window.sh [SECONDS]   # how long it runs before the pause (default 8)
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$HERE/setup.sh"
WAIT="${1:-8}"
TMP="$(mktemp -d)"
exec 3< <(Xvfb -displayfd 1 -screen 0 1280x800x24 -nolisten tcp 2>/dev/null)
XPID=$!
read -r NUM <&3
export DISPLAY=":$NUM"
cleanup() { kill "$XPID" 2>/dev/null || true; rm -rf "$TMP"; }
trap cleanup EXIT
unset SDL_VIDEODRIVER
"$ROOT/.venv/bin/swarmphys" run hall-100x60 --view --no-video --every 20 --quiet --state "$TMP/s.json" &
RUN=$!
WID="$(timeout 60 xdotool search --sync --pid "$RUN" | head -n 1)"
xdotool windowfocus --sync "$WID"
sleep "$WAIT"
xdotool key space
sleep 0.5
import -window "$WID" "$ROOT/render/window.png"
xdotool key q
wait "$RUN" || true
echo "wrote $ROOT/render/window.png" >&2
