#!/usr/bin/env bash
# The scorer's Python environment (../shared/bench/requirements.txt) in .venv-score.
set -euo pipefail
cd "$(dirname "$0")/.."
REQ=../shared/bench/requirements.txt
[ -f "$REQ" ] || { echo "setup-scorer: $REQ not found (../shared must sit beside the project)" >&2; exit 1; }
if [ ! -x .venv-score/bin/python ] || ! .venv-score/bin/python -c "import shapely, networkx, psycopg, numpy" 2>/dev/null; then
  python3 -m venv .venv-score
  .venv-score/bin/pip install -q -r "$REQ"
fi
echo "setup-scorer: .venv-score ready" >&2
