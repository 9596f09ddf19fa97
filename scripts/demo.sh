#!/usr/bin/env bash
# The README's first command: PostGIS up, build, run `indoorload demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-postgis.sh
cargo build --release
export DATABASE_URL="${DATABASE_URL:-postgres://postgres@127.0.0.1:5432/indoorload}"
exec ./target/release/indoorload demo "$@"
