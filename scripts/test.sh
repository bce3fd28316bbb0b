#!/usr/bin/env bash
# Set up (first time) and run every check: lint (ruff), format (ruff format), types (mypy), then
# the test suite (pytest). Any finding fails the command.
#   bash scripts/test.sh                 # everything
#   bash scripts/test.sh tests/unit/test_x.py # the static checks, then one test file
set -euo pipefail
SWARMPHYS_EXTRAS="test,dev" source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$ROOT"
BIN="$ROOT/.venv/bin"
echo "== ruff check" >&2
"$BIN/ruff" check swarmphys tests benchmarks scripts
echo "== ruff format --check" >&2
"$BIN/ruff" format --check swarmphys tests benchmarks scripts
echo "== mypy" >&2
"$BIN/mypy"
echo "== pytest" >&2
# Tests in parallel, a worker per core; the tests of one xdist group (the whole runs that share a
# cache) stay on one worker.
exec "$BIN/python" -m pytest -n auto --dist loadgroup "$@"
