#!/usr/bin/env bash
# Regenerate tests/fixtures/upgrade-3bfa16b/, the old database of tests/e2e/upgrade.rs:
# build the release at commit 3bfa16b once (from git history, its own target
# directory), let it make and load a database as a user of that release did
# (`simulate tiny`, `ingest … --dataset old_scan`), and keep database.sql.gz,
# a plain pg_dump of that database (no owners, no grants). The migrations that
# release embedded are V1-V5 of migrations/ (their text never changes; the test
# checks that refinery accepts them on the restored database).
# Needs git history, cargo, PostGIS (scripts/setup-postgis.sh) and pg_dump.
set -euo pipefail
cd "$(dirname "$0")/.."
rel=3bfa16b
out="tests/fixtures/upgrade-$rel"
work="${INDOORLOAD_FIXTURE_WORK:-target/upgrade-fixture-$rel}"
pg="${INDOORLOAD_TEST_PG:-postgres://postgres@127.0.0.1:5432}"
db="indoorload_fixture_$rel"

mkdir -p "$work"
work="$(cd "$work" && pwd)"
if [ ! -x "$work/indoorload" ]; then
  rm -rf "$work/src" && mkdir -p "$work/src"
  git archive --format=tar "$rel" | tar -x -C "$work/src"
  (cd "$work/src" && CARGO_PROFILE_RELEASE_DEBUG=0 cargo build --release --bin indoorload --target-dir "$work/target")
  cp "$work/target/release/indoorload" "$work/indoorload"
fi
old="$work/indoorload"

psql "$pg/postgres" -qAtX -v ON_ERROR_STOP=1 -c "DROP DATABASE IF EXISTS $db WITH (FORCE)" -c "CREATE DATABASE $db"
rm -rf "$work/scene"
export NO_COLOR=1 DATABASE_URL="$pg/$db"
"$old" simulate tiny -o "$work/scene"
"$old" ingest "$work/scene/cloud.laz" --trajectory "$work/scene/trajectory.txt" --dataset old_scan

rm -rf "$out" && mkdir -p "$out"
pg_dump --no-owner --no-privileges --format=plain "$pg/$db" | gzip -9n > "$out/database.sql.gz"
psql "$pg/postgres" -qAtX -c "DROP DATABASE IF EXISTS $db WITH (FORCE)"
echo "make-upgrade-fixture: $out/database.sql.gz, $(du -h "$out/database.sql.gz" | cut -f1)"
