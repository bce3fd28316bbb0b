# Sourced by run.sh and test.sh: create .venv with Python >= 3.11 when missing and install
# swarmphys into it, with the extras named in SWARMPHYS_EXTRAS ("" = the runtime only, what
# `swarmphys run` needs; test.sh asks for "test,dev"). Each set of extras installs once.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PY="${PYTHON:-python3}"
EXTRAS="${SWARMPHYS_EXTRAS:-}"
if [ ! -x "$ROOT/.venv/bin/python" ]; then
  "$PY" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "swarmphys needs Python >= 3.11")'
  "$PY" -m venv "$ROOT/.venv"
fi
STAMP="$ROOT/.venv/.swarmphys-installed${EXTRAS:+-${EXTRAS//,/-}}"
if [ ! -f "$STAMP" ] || [ "$ROOT/pyproject.toml" -nt "$STAMP" ]; then
  echo "swarmphys: installing into $ROOT/.venv${EXTRAS:+ with extras [$EXTRAS]} (once) ..." >&2
  LOG="$ROOT/.venv/install.log"
  BIN="$ROOT/.venv/bin"
  # uv installs the same packages as pip in a fraction of the time (parallel downloads and
  # installs); pip bootstraps it from PyPI once. SWARMPHYS_INSTALLER=pip, or a
  # machine where uv cannot be had, installs with pip alone.
  if [ "${SWARMPHYS_INSTALLER:-uv}" = uv ] && [ ! -x "$BIN/uv" ]; then
    "$BIN/python" -m pip install --disable-pip-version-check -q uv >"$LOG" 2>&1 || true
  fi
  TARGET="$ROOT${EXTRAS:+[$EXTRAS]}"
  if ! { [ "${SWARMPHYS_INSTALLER:-uv}" = uv ] && [ -x "$BIN/uv" ] &&
         "$BIN/uv" pip install --python "$BIN/python" -q -e "$TARGET" >>"$LOG" 2>&1; } &&
     ! "$BIN/python" -m pip install --disable-pip-version-check -q -e "$TARGET" >>"$LOG" 2>&1; then
    tail -n 30 "$LOG" >&2
    echo "swarmphys: installation failed; full log in $LOG" >&2
    exit 1
  fi
  touch "$STAMP"
fi
# Byte-compile what is installed, once per installation: uv writes no .pyc files, and where
# PYTHONDONTWRITEBYTECODE is set no process caches them either, so every start (each test
# worker, each CLI run, each sweep worker) would compile numpy, scipy, shapely and the rest
# again, about 3 s a process on 2 cores.
COMPILED="$ROOT/.venv/.swarmphys-compiled"
if [ ! -f "$COMPILED" ] || [ "$STAMP" -nt "$COMPILED" ]; then
  SITE="$("$ROOT/.venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
  "$ROOT/.venv/bin/python" -m compileall -q -j 0 "$SITE" "$ROOT/swarmphys" >/dev/null 2>&1 || true
  touch "$COMPILED"
fi
export SDL_VIDEODRIVER="${SDL_VIDEODRIVER:-dummy}"
