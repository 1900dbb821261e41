#!/usr/bin/env bash
# Installs what geartwin needs on a fresh machine (Debian-like, as root or with
# sudo), then builds the release binary once. Idempotent: quick when all is there.
set -euo pipefail
cd "$(dirname "$0")/.."

# System packages. The TVMS, scene and plotting parts need none beyond a C
# toolchain for build scripts; the list grows with the renderer (Mesa, Vulkan).
PACKAGES=(gcc pkg-config)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq "${missing[@]}"
fi

if ! command -v cargo >/dev/null 2>&1; then
  [ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"
fi
command -v cargo >/dev/null 2>&1 || { echo "setup: geartwin needs a Rust toolchain (rustup, Rust >= 1.85)" >&2; exit 1; }

# One target directory outside the clone keeps the build cache between runs.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/geartwin-target}"
# `--no-build`: tools/test.sh builds through `cargo test` instead (the test build
# unifies the dev-dependencies' features, so a plain build first would compile
# part of the tree twice, rerun's crates among it).
if [ "${1:-}" != "--no-build" ]; then
  cargo build --release --quiet
fi
