# Sourced by run.sh and test.sh: create .venv with Python >= 3.11 when missing, install swarmphys.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PY="${PYTHON:-python3}"
if [ ! -x "$ROOT/.venv/bin/python" ]; then
  "$PY" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "swarmphys needs Python >= 3.11")'
  "$PY" -m venv "$ROOT/.venv"
fi
STAMP="$ROOT/.venv/.swarmphys-installed"
if [ ! -f "$STAMP" ] || [ "$ROOT/pyproject.toml" -nt "$STAMP" ]; then
  echo "swarmphys: installing into $ROOT/.venv (first run only) ..." >&2
  LOG="$ROOT/.venv/install.log"
  if ! { "$ROOT/.venv/bin/python" -m pip install --upgrade pip \
         && "$ROOT/.venv/bin/python" -m pip install -e "$ROOT[test,dev]"; } >"$LOG" 2>&1; then
    tail -n 30 "$LOG" >&2
    echo "swarmphys: installation failed; full log in $LOG" >&2
    exit 1
  fi
  touch "$STAMP"
fi
export SDL_VIDEODRIVER="${SDL_VIDEODRIVER:-dummy}"
