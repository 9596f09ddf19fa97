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
# The simscan buildings of tests/e2e, scanned ahead at the lowest priority on
# the CPU the build and the fast tier leave idle (common::simscan_once).
setsid bash scripts/prefetch-scans.sh &
prefetch=$!
trap 'kill -- -$prefetch 2>/dev/null || true' EXIT
# One build of every target with the release's code (profile `ci`: the release
# without debuginfo, which made linking the test binaries slow): the library,
# the binary, the two test binaries, the examples.
profile=(--profile ci)
cargo build "${profile[@]}" --workspace --all-targets
mkdir -p target
skips=target/test-skips.txt
log=target/test-output.txt
rm -f "$skips" "$log"
status=0
# INDOORLOAD_TEST_ARGS: more arguments for the test harness of the unit tests and
# test binaries (e.g. `-Z unstable-options --report-time` with
# CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUNNER="env RUSTC_BOOTSTRAP=1").
read -r -a extra <<< "${INDOORLOAD_TEST_ARGS:-}"
tier() {
  local what="$1"
  shift
  echo "test: $what" >&2
  local t0=$SECONDS
  "$@" 2>&1 | tee -a "$log" || status=$?
  echo "test: $what: $((SECONDS - t0)) s" | tee -a "$log" >&2
}
# Fast tier, no PostGIS: the unit tests, tests/offline, the doctests.
tier "unit tests and tests/offline" cargo test "${profile[@]}" --workspace --lib --bins --test offline -- --test-threads=2 "${extra[@]}"
tier "doctests" cargo test "${profile[@]}" --workspace --doc -- --test-threads=2
# Everything against PostGIS, end to end through the binary (tests/e2e).
tier "end to end (tests/e2e)" cargo test "${profile[@]}" --test e2e -- --test-threads=2 "${extra[@]}"
# Many loads at once for 60 s, on a cluster of its own, after the other tests.
if [ "$(id -u)" = 0 ] && command -v pg_createcluster >/dev/null; then
  tier "soak (scripts/soak.sh 60)" bash scripts/soak.sh 60
elif [ -n "${CI:-}" ]; then
  echo "test: the soak cannot run here (it needs root and pg_createcluster)" | tee -a "$log" >&2
  status=1
else
  echo "scripts/soak.sh: needs root and pg_createcluster" >> "$skips"
fi
echo "test: results (unit tests of the library and the binary, tests/offline, doctests, tests/e2e, the soak):" >&2
grep -E '^test result:|^test: .*: [0-9]+ s$|^soak: ' "$log" >&2 || true
n=0
[ -f "$skips" ] && n=$(wc -l < "$skips")
if [ "$n" -gt 0 ]; then
  echo "test: $n test(s) SKIPPED (they fail under CI=true):" >&2
  sed 's/^/  /' "$skips" >&2
else
  echo "test: 0 tests skipped${CI:+ (CI=$CI: a test that cannot run fails)}" >&2
fi
exit "$status"
