#!/usr/bin/env bash
# Many loads at once, bounded. For SECONDS (default 600, at most 600), on a
# PostgreSQL cluster of its own (pg_createcluster on a free port, dropped at
# the end; run as root):
#   - 4 loops ingesting 4 datasets (a, b, c, d);
#   - 2 loops replacing one dataset (shared) at once;
#   - 1 loop of `process --from doors` on another (proc);
#   - 8 readers querying the QGIS views and asking `route`, in a loop.
# Every command must end complete or with one clear error (no panic, no hang:
# each is given 180 s), and afterwards every dataset must be whole: the same
# counts and checksum of its layers as a lone ingest of the same scan (old and
# new are the same scan, so "the old one or the new one" is that one).
# Prints the counts and the readers' latency p50 / p99. Exit 1 on any failure.
#
#   bash scripts/soak.sh [SECONDS]          # INDOORLOAD_BIN (default target/ci/indoorload)
set -euo pipefail
cd "$(dirname "$0")/.."
SECS="${1:-600}"
[ "$SECS" -ge 1 ] && [ "$SECS" -le 600 ] || { echo "soak: SECONDS must be 1..600" >&2; exit 2; }
BIN="$(realpath "${INDOORLOAD_BIN:-target/ci/indoorload}")"
[ -x "$BIN" ] || { echo "soak: no binary at $BIN (cargo build --profile ci)" >&2; exit 2; }
[ "$(id -u)" = 0 ] && command -v pg_createcluster >/dev/null || { echo "soak: needs root and pg_createcluster" >&2; exit 2; }

work="$(mktemp -d /tmp/indoorload-soak.XXXXXX)"
cluster="ilsoak$$"
port=""
for p in $(seq 5570 5610); do
  if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then port=$p; break; fi
done
[ -n "$port" ] || { echo "soak: no free port in 5570..5610" >&2; exit 2; }
cleanup() {
  pkill -P $$ 2>/dev/null || true
  pg_dropcluster 15 "$cluster" --stop >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
pg_createcluster 15 "$cluster" -p "$port" --start -- --auth=trust >/dev/null
psql "postgres://postgres@127.0.0.1:$port/postgres" -qAt -c "CREATE DATABASE soak"
export DATABASE_URL="postgres://postgres@127.0.0.1:$port/soak" NO_COLOR=1

"$BIN" -q simulate tiny -o "$work/tiny" >/dev/null
cloud="$work/tiny/cloud.laz"
traj="$work/tiny/trajectory.txt"

# A dataset's layers as one line: counts and a checksum of the space outlines
# (to the micrometre: their last bits follow the order the cloud was read in).
layers() {
  psql "$DATABASE_URL" -qAt -c "SELECT concat_ws(' ', (SELECT count(*) FROM ds_$1.spaces), (SELECT count(*) FROM ds_$1.doors),
    (SELECT count(*) FROM ds_$1.navigation_edges), (SELECT count(*) FROM ds_$1.walkable_voxels),
    (SELECT md5(string_agg(ST_AsEWKT(ST_SnapToGrid(geom, 1e-6)), ';' ORDER BY id)) FROM ds_$1.spaces))"
}

# The reference, a lone ingest; then a first version of every dataset, all at once.
"$BIN" -q ingest "$cloud" --trajectory "$traj" --dataset ref >/dev/null
pids=()
for d in a b c d shared proc; do
  "$BIN" -q ingest "$cloud" --trajectory "$traj" --dataset "$d" >/dev/null & pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || { echo "soak: a first ingest failed" >&2; exit 1; }; done
ref="$(layers ref)"
doors="$(psql "$DATABASE_URL" -qAt -c "SELECT min(id) || ' ' || max(id) FROM ds_ref.doors")"
from_door="door:${doors% *}"
to_door="door:${doors#* }"

log="$work/log"
mkdir -p "$log"
deadline=$((SECONDS + SECS))
# One command of a worker: its exit code, how long it took, its last error line.
once() { # worker n command...
  local w=$1 n=$2
  shift 2
  local t0 rc=0
  t0=$(date +%s%N)
  timeout 180 "$@" >"$log/$w.$n.out" 2>"$log/$w.$n.err" || rc=$?
  echo "$w $rc $((($(date +%s%N) - t0) / 1000000))" >>"$log/$w.results"
}
loop() { # worker command...
  local w=$1 n=0
  shift
  while [ "$SECONDS" -lt "$deadline" ]; do
    n=$((n + 1))
    once "$w" "$n" "$@"
  done
}
reader() { # worker index
  local w=$1 i=$2 n=0 ds
  local sets=(a b c d shared proc)
  while [ "$SECONDS" -lt "$deadline" ]; do
    n=$((n + 1))
    ds=${sets[$(((i + n) % 6))]}
    case $((n % 3)) in
      0) once "$w" "$n" "$BIN" -q route --dataset "$ds" --from "$from_door" --to "$to_door" ;;
      1) once "$w" "$n" psql "$DATABASE_URL" -qAt -v ON_ERROR_STOP=1 -c "SELECT count(*), sum(ST_Area(geom)) FROM ds_$ds.spaces" ;;
      2) once "$w" "$n" psql "$DATABASE_URL" -qAt -v ON_ERROR_STOP=1 -c "SELECT count(*), sum(ST_Length(geom)) FROM ds_$ds.navigation_edges" ;;
    esac
  done
}
for d in a b c d; do loop "ingest_$d" "$BIN" -q ingest "$cloud" --trajectory "$traj" --dataset "$d" & done
for k in 1 2; do loop "replace_$k" "$BIN" -q ingest "$cloud" --trajectory "$traj" --dataset shared & done
loop process "$BIN" -q process --dataset proc --from doors &
for r in $(seq 1 8); do reader "reader_$r" "$r" & done
wait

fail=0
# Every command complete, or one clear error.
for f in "$log"/*.err; do
  base="${f%.err}"
  w="$(basename "$base")"
  w="${w%.*}"
  rc="$(awk -v n="${base##*.}" 'NR == n { print $2 }' "$log/$w.results")"
  if [ "$rc" = 124 ]; then
    echo "soak: $w command ${base##*.} hung for 180 s: $(tail -n 2 "$f")" >&2
    fail=1
  elif grep -q panicked "$f"; then
    echo "soak: $w command ${base##*.} panicked: $(grep -m1 panicked "$f")" >&2
    fail=1
  elif [ "$rc" != 0 ] && [ "$(grep -cE '^(error|ERROR|psql: error)' "$f")" != 1 ]; then
    echo "soak: $w command ${base##*.} failed (exit $rc) without one clear error: $(tail -n 3 "$f")" >&2
    fail=1
  fi
done
# Every dataset whole, as a lone ingest made it; no load left half done.
for d in a b c d shared proc; do
  got="$(layers "$d")"
  if [ "$got" != "$ref" ]; then
    echo "soak: dataset $d is not whole: $got, a lone ingest gives $ref" >&2
    fail=1
  fi
done
left="$(psql "$DATABASE_URL" -qAt -c "SELECT count(*) FROM indoor.dataset WHERE status = 'loading' OR name IS NULL")"
[ "$left" = 0 ] || { echo "soak: $left load(s) left half done" >&2; fail=1; }

count() { cat "$log"/$1*.results 2>/dev/null | awk -v ok="$2" '($2 == 0) == (ok == 1)' | wc -l; }
for kind in ingest_ replace_ process reader_; do
  printf 'soak: %-8s %4d complete, %3d ended with a clear error\n' "${kind%_}" "$(count "$kind" 1)" "$(count "$kind" 0)"
done
cat "$log"/reader_*.results | awk '$2 == 0 { print $3 }' | sort -n | awk '
  { v[NR] = $1 }
  END { if (NR == 0) { print "soak: no reader query completed"; exit 1 }
        p50 = v[int((NR - 1) * 0.50) + 1]; p99 = v[int((NR - 1) * 0.99) + 1]
        printf "soak: readers: %d queries in the soak, latency p50 %d ms, p99 %d ms\n", NR, p50, p99 }' || fail=1
if [ "$fail" = 0 ]; then
  echo "soak: $SECS s: no deadlock, every command complete or one clear error, every dataset whole"
fi
exit "$fail"
