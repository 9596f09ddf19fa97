#!/usr/bin/env bash
# Quality on buildings the pipeline was not tuned on: seeds 1..N of
# the second scanner model's random building (../shared/bench/simscan.py
# --scene R), plus the built-in `indoorload simulate` scenes; each scan is
# ingested with the full extraction and scored (../shared/bench/score.py), and
# aggregate.py pools the reports. Prints one AGG line for the random
# buildings, one for the built-in scenes and one for all of them.
#
#   bash scripts/score-random.sh [N]           # N defaults to 20
#   SEEDS="3 7 11" bash scripts/score-random.sh  # an explicit seed list
#
# Environment: DATABASE_URL (default: database indoorload_random on the local
# server), INDOORLOAD_SIM_DIR (where the scans are cached, default
# out/random; a seed already simulated there is reused), SCENES (built-in
# scenes, default "tiny office two_storey"; empty for none), SCORES_DIR
# (reports, default out/random/scores), INDOORLOAD_BIN (the binary to score).
set -euo pipefail
cd "$(dirname "$0")/.."
N="${1:-20}"
SEEDS="${SEEDS:-$(seq 1 "$N")}"
SCENES="${SCENES-tiny office two_storey}"
SIM="${INDOORLOAD_SIM_DIR:-out/random}"
OUT="${SCORES_DIR:-out/random/scores}"
export DATABASE_URL="${DATABASE_URL:-postgres://postgres@127.0.0.1:5432/indoorload_random}"
PY=.venv-score/bin/python
BENCH=../shared/bench
[ -x "$PY" ] || bash scripts/setup-scorer.sh >/dev/null
BIN="${INDOORLOAD_BIN:-./target/release/indoorload}"
[ -x "$BIN" ] || cargo build --release
mkdir -p "$OUT"
rm -f "$OUT"/*.json

score() { # name dir cloud
  local name=$1 dir=$2 cloud=$3
  if ! $BIN -q ingest "$cloud" --trajectory "$dir/trajectory.txt" --dataset "$name" > "$OUT/$name.log" 2>&1; then
    echo "score-random: ingest of $name failed: $(tail -n 1 "$OUT/$name.log")" >&2
    return 0
  fi
  $PY "$BENCH/score.py" --truth "$dir/truth.json" --dataset "$name" > "$OUT/$name.json"
  printf '%-11s %s\n' "$name" "$(tail -n 1 "$OUT/$name.json")"
}

for s in $SEEDS; do
  dir="$SIM/r$s"
  if [ ! -f "$dir/truth.json" ]; then
    $PY "$BENCH/simscan.py" --scene R --seed "$s" -o "$dir" --quiet >/dev/null
  fi
  score "r$s" "$dir" "$(ls "$dir"/cloud.la? | head -n 1)"
done
for sc in $SCENES; do
  dir="$SIM/own/$sc"
  [ -f "$dir/truth.json" ] || $BIN -q simulate "$sc" -o "$dir" >/dev/null
  score "$sc" "$dir" "$dir/cloud.laz"
done

shopt -s nullglob
random=("$OUT"/r*.json)
own=()
for sc in $SCENES; do [ -f "$OUT/$sc.json" ] && own+=("$OUT/$sc.json"); done
[ ${#random[@]} -gt 0 ] && echo "random   $($PY "$BENCH/aggregate.py" "${random[@]}")"
[ ${#own[@]} -gt 0 ] && echo "built-in $($PY "$BENCH/aggregate.py" "${own[@]}")"
echo "all      $($PY "$BENCH/aggregate.py" "${random[@]}" "${own[@]}")"
