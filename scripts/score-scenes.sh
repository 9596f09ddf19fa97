#!/usr/bin/env bash
# Quality measurement: simulate each built-in scene (or the scenes named as
# arguments), ingest it with the full extraction into DATABASE_URL, and print
# the scorer's SUMMARY line (../shared/bench/score.py) per scene.
#   bash scripts/score-scenes.sh [tiny office two_storey]
set -euo pipefail
cd "$(dirname "$0")/.."
export DATABASE_URL="${DATABASE_URL:-postgres://postgres@127.0.0.1:5432/indoorload_score}"
[ -x .venv-score/bin/python ] || bash scripts/setup-scorer.sh >/dev/null
[ -x target/release/indoorload ] || cargo build --release
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(tiny office two_storey)
for s in "${scenes[@]}"; do
  dir="out/score/$s"
  ./target/release/indoorload -q simulate "$s" -o "$dir" >/dev/null
  ./target/release/indoorload -q ingest "$dir/cloud.laz" --trajectory "$dir/trajectory.txt" --dataset "$s" >/dev/null
  ./target/release/indoorload -q plot --dataset "$s" -o "$dir/plan.png" >/dev/null
  printf '%-11s ' "$s"
  .venv-score/bin/python ../shared/bench/score.py --truth "$dir/truth.json" --dataset "$s" > "$dir/score.json"
  tail -n 1 "$dir/score.json"
done
