#!/usr/bin/env bash
# The README's main job: set up, then run `geartwin demo` on the shipped rig A.
# Everything goes to out/demo/ with an index.html that links it.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/geartwin-target}"
"$CARGO_TARGET_DIR/release/geartwin" demo --out out/demo "$@"
echo "open out/demo/index.html"
