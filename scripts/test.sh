#!/usr/bin/env bash
# The README's test command: PostGIS up, a fresh test database, the scorer's
# Python, then the whole suite against the real PostGIS. A test that cannot run
# here (no QGIS, GDAL, xmllint, pgRouting…) fails when CI=true; otherwise it is
# skipped, and the count and reasons are printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-postgis.sh
bash scripts/setup-scorer.sh
bash scripts/setup-qgis.sh || echo "test: QGIS unavailable: $(cat /tmp/indoorload-qgis-skip-reason 2>/dev/null)" >&2
export INDOORLOAD_TEST_PG="${INDOORLOAD_TEST_PG:-postgres://postgres@127.0.0.1:5432}"
psql "$INDOORLOAD_TEST_PG/postgres" -qAt -c "DROP DATABASE IF EXISTS indoorload_test WITH (FORCE)" -c "CREATE DATABASE indoorload_test"
export DATABASE_URL="$INDOORLOAD_TEST_PG/indoorload_test"
cargo build --release --workspace --all-targets
mkdir -p target
skips=target/test-skips.txt
rm -f "$skips"
status=0
cargo test --release --workspace -- --test-threads=2 || status=$?
n=0
[ -f "$skips" ] && n=$(wc -l < "$skips")
if [ "$n" -gt 0 ]; then
  echo "test: $n test(s) SKIPPED (they fail under CI=true):" >&2
  sed 's/^/  /' "$skips" >&2
else
  echo "test: 0 tests skipped${CI:+ (CI=$CI: a test that cannot run fails)}" >&2
fi
exit "$status"
