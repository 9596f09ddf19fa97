#!/usr/bin/env bash
# Quality on buildings the pipeline was not tuned on: seeds 1..N of
# the second scanner model's random building (../shared/bench/simscan.py
# --scene R), plus the built-in `indoorload simulate` scenes; each scan is
# ingested with the full extraction and scored (../shared/bench/score.py), and
# aggregate.py pools the reports. Prints one AGG line for the random
# buildings, one for the built-in scenes and one for all of them.
#
#   bash scripts/score-random.sh [N]           # N defaults to 20
#   SEEDS="3 7 11" bash scripts/score-random.sh  # an explicit seed list (SEEDS= for none)
#
# Also the generated plan families of `indoorload simulate plan:<family>:<seed>`
# (PLANS, default "corridors halls", each over PLAN_SEEDS, default 1..12).
# JOBS (default 2) buildings are scanned and scored at once. ARTEFACTS (e.g.
# "all" or "mixed-pixels,ghosts") adds the simulator's artefacts of real scans
# to the buildings `indoorload simulate` scans (not to simscan.py's), cached
# apart in out/random-ARTEFACTS.
#
# Environment: DATABASE_URL (default: database indoorload_random on the local
# server), INDOORLOAD_SIM_DIR (where the scans are cached, default
# out/random; a seed already simulated there is reused), SCENES (built-in
# scenes, default "tiny office two_storey"; empty for none), SCORES_DIR
# (reports, default out/random/scores), INDOORLOAD_BIN (the binary to score).
set -euo pipefail
cd "$(dirname "$0")/.."
N="${1:-20}"
SEEDS="${SEEDS-$(seq 1 "$N")}"
SCENES="${SCENES-tiny office two_storey}"
ARTEFACTS="${ARTEFACTS:-}"
SIM="${INDOORLOAD_SIM_DIR:-out/random${ARTEFACTS:+-$ARTEFACTS}}"
OUT="${SCORES_DIR:-out/random/scores}"
export DATABASE_URL="${DATABASE_URL:-postgres://postgres@127.0.0.1:5432/indoorload_random}"
PY=.venv-score/bin/python
BENCH=../shared/bench
[ -x "$PY" ] || bash scripts/setup-scorer.sh >/dev/null
BIN="${INDOORLOAD_BIN:-./target/release/indoorload}"
[ -x "$BIN" ] || cargo build --release
mkdir -p "$OUT"
rm -f "$OUT"/*.json

PLANS="${PLANS-corridors halls}"
PLAN_SEEDS="${PLAN_SEEDS:-$(seq 1 12)}"
export BIN SIM OUT PY BENCH DATABASE_URL ARTEFACTS

# one building: simulate it unless cached, ingest it, score it
one() {
  local name=$1 dir cloud
  case "$name" in
    r[0-9]*)
      dir="$SIM/$name"
      [ -f "$dir/truth.json" ] || $PY "$BENCH/simscan.py" --scene R --seed "${name#r}" -o "$dir" --quiet >/dev/null ;;
    *_[0-9]*)
      dir="$SIM/plans/$name"
      [ -f "$dir/truth.json" ] || $BIN -q simulate "plan:${name%_*}:${name##*_}" -o "$dir" ${ARTEFACTS:+--artefact "$ARTEFACTS"} >/dev/null ;;
    *)
      dir="$SIM/own/$name"
      [ -f "$dir/truth.json" ] || $BIN -q simulate "$name" -o "$dir" ${ARTEFACTS:+--artefact "$ARTEFACTS"} >/dev/null ;;
  esac
  cloud="$(ls "$dir"/cloud.la? | head -n 1)"
  if ! $BIN -q ingest "$cloud" --trajectory "$dir/trajectory.txt" --dataset "$name" > "$OUT/$name.log" 2>&1; then
    echo "score-random: ingest of $name failed: $(tail -n 1 "$OUT/$name.log")" >&2
    return 0
  fi
  $PY "$BENCH/score.py" --truth "$dir/truth.json" --dataset "$name" > "$OUT/$name.json"
  printf '%-13s %s\n' "$name" "$(tail -n 1 "$OUT/$name.json")"
}
export -f one

names=()
for s in $SEEDS; do names+=("r$s"); done
for f in $PLANS; do for s in $PLAN_SEEDS; do names+=("${f}_$s"); done; done
for sc in $SCENES; do names+=("$sc"); done
printf '%s\n' "${names[@]}" | xargs -P "${JOBS:-2}" -I{} bash -c 'one "$@"' _ {}

shopt -s nullglob
agg() { # label files...
  local label=$1
  shift
  if [ $# -gt 0 ]; then printf '%-9s %s\n' "$label" "$($PY "$BENCH/aggregate.py" "$@")"; fi
}
random=("$OUT"/r[0-9]*.json)
own=()
for sc in $SCENES; do [ -f "$OUT/$sc.json" ] && own+=("$OUT/$sc.json"); done
agg random "${random[@]}"
for f in $PLANS; do agg "$f" "$OUT/${f}"_[0-9]*.json; done
agg built-in "${own[@]}"
agg all "$OUT"/*.json
