#!/usr/bin/env bash
# The README's test command: set up, check formatting and lints, run every test.
# Slow checks live in benchmarks (cargo bench), not here.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh --no-build
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/geartwin-target}"
cargo fmt --check
cargo test --release
cargo clippy --release --all-targets --quiet -- -D warnings
