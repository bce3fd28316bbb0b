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
  "$ROOT/.venv/bin/python" -m pip install --quiet --upgrade pip
  "$ROOT/.venv/bin/python" -m pip install --quiet -e "$ROOT[test]"
  touch "$STAMP"
fi
export SDL_VIDEODRIVER="${SDL_VIDEODRIVER:-dummy}"
