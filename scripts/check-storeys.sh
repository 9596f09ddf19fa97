#!/usr/bin/env bash
# Storeys check (issue 15) on simulated buildings: ingest each scan directory
# (cloud.laz or cloud.las + trajectory.txt), then check that every space, door, node and edge
# has a storey and that the stored QGIS project, opened in real QGIS, shows per
# storey exactly the feature counts SQL gives (tests/qgis/check_project.py).
#   bash scripts/check-storeys.sh [DIR ...]     (default /work/sim/r1 .. r10)
# One line per dataset; exit status 1 when any check failed.
set -uo pipefail
cd "$(dirname "$0")/.."
export DATABASE_URL="${DATABASE_URL:-postgres://postgres@127.0.0.1:5432/indoorload_storeys}"
cargo build --release --quiet --bin indoorload --example project_expect || exit 1
dirs=("$@")
[ ${#dirs[@]} -gt 0 ] || dirs=(/work/sim/r{1..10})
db="${DATABASE_URL##*/}"
xdg="$(mktemp -d)"; chmod 700 "$xdg"
fail=0
for d in "${dirs[@]}"; do
  name="$(basename "$d")"
  out="out/check-storeys/$name"; mkdir -p "$out"
  cloud="$d/cloud.laz"; [ -f "$cloud" ] || cloud="$d/cloud.las"
  if ! ./target/release/indoorload -q ingest "$cloud" --trajectory "$d/trajectory.txt" --dataset "$name" > "$out/ingest.log" 2>&1; then
    echo "$name: FAIL ingest (see $out/ingest.log)"; fail=1; continue
  fi
  nulls="$(psql "$DATABASE_URL" -qAtX -c "
    SELECT string_agg(t || '=' || n, ' ') FROM (
      SELECT 'space' AS t, count(*) FILTER (WHERE s.storey IS NULL) AS n FROM indoor.space s JOIN indoor.dataset x ON x.id = s.dataset_id AND x.name = '$name'
      UNION ALL SELECT 'door', count(*) FILTER (WHERE s.storey IS NULL) FROM indoor.door s JOIN indoor.dataset x ON x.id = s.dataset_id AND x.name = '$name'
      UNION ALL SELECT 'node', count(*) FILTER (WHERE s.storey IS NULL) FROM indoor.node s JOIN indoor.dataset x ON x.id = s.dataset_id AND x.name = '$name'
      UNION ALL SELECT 'edge', count(*) FILTER (WHERE s.storey IS NULL OR s.storey_to IS NULL) FROM indoor.edge s JOIN indoor.dataset x ON x.id = s.dataset_id AND x.name = '$name') c")"
  counts="$(psql "$DATABASE_URL" -qAtX -c "SELECT string_agg(format('%s:%s doors/%s nodes/%s edges', name, n_doors, n_nodes, n_edges), ', ' ORDER BY storey) FROM indoor.storeys('$name')")"
  ./target/release/examples/project_expect "$name" > "$out/expect.json"
  srid="$(psql "$DATABASE_URL" -qAtX -c "SELECT srid FROM indoor.dataset WHERE name = '$name'")"
  if XDG_RUNTIME_DIR="$xdg" QT_QPA_PLATFORM=offscreen /usr/bin/python3 tests/qgis/check_project.py --dbname "$db" --project "$name" \
       --expect "$out/expect.json" --png-prefix "$out/storey" > "$out/qgis.log" 2>&1; then qgis="QGIS counts = SQL ($(grep -c '^ok' "$out/qgis.log") checks)"
  else qgis="FAIL QGIS ($(grep -c '^FAIL' "$out/qgis.log") failed, see $out/qgis.log)"; fail=1; fi
  case "$nulls" in *=[1-9]*) nulls="FAIL without storey: $nulls"; fail=1;; *) nulls="every row has a storey";; esac
  echo "$name (SRID $srid): $counts; $nulls; $qgis"
done
rm -rf "$xdg"
exit $fail
