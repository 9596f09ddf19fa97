#!/usr/bin/env bash
# Scan the simscan buildings the end-to-end tests use (../shared/bench/simscan.py
# --scene R --seed N) ahead of them, at the lowest priority, so the scans run on
# the CPU the build and the other tests leave idle. Each lands in
# target/test-scans/rN when complete (written to rN.partial first); the tests
# (common::simscan_once) take it from there, wait for one under way, or scan it
# themselves. SEEDS: the seeds, in the order the tests reach them.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv-score/bin/python
out=target/test-scans
mkdir -p "$out"
for s in ${SEEDS:-4 22 2 14 24 3}; do
  [ -f "$out/r$s/truth.json" ] && continue
  rm -rf "$out/r$s.partial"
  mkdir -p "$out/r$s.partial"
  if nice -n 19 "$PY" ../shared/bench/simscan.py --scene R --seed "$s" -o "$out/r$s.partial" --quiet > "$out/r$s.partial/log.txt" 2>&1; then
    mv "$out/r$s.partial" "$out/r$s"
  else
    echo "prefetch-scans: seed $s failed: $(tail -n 1 "$out/r$s.partial/log.txt")" >&2
    rm -rf "$out/r$s.partial"
  fi
done
