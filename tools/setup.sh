#!/usr/bin/env bash
# Installs what geartwin needs on a fresh machine (Debian-like, as root or with
# sudo), then builds the release binary once. Idempotent: quick when all is there.
#
#   tools/setup.sh            system packages, the Python venv, the release build
#   tools/setup.sh --no-build the same without the build
set -euo pipefail
cd "$(dirname "$0")/.."

# System packages: a C toolchain for build scripts; for the headless renderer
# (`geartwin render`, `simulate --frames`) Mesa's software rasterisers with their
# loaders: lavapipe (Vulkan: mesa-vulkan-drivers + libvulkan1) and llvmpipe
# (GL through EGL/GBM: libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1); wgpu finds
# whichever is there and prefers Vulkan (../shared/NOTES-deps.md). python3-venv
# for the rerun read-back venv below.
PACKAGES=(gcc pkg-config mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1 python3-venv)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi

# Python venv with the rerun SDK of the same version as the Rust crate
# (re_sdk 0.36.3): tools/rrd_summary.py reads `.rrd` files back in the tests.
# Analytics off at once: offline, the rerun CLI otherwise hangs for ~40 s.
VENV="${GEARTWIN_VENV:-$HOME/.cache/geartwin-venv}"
RERUN_VERSION="0.36.3"
if ! "$VENV/bin/python" -c "import rerun, sys; sys.exit(rerun.__version__ != '$RERUN_VERSION')" >/dev/null 2>&1; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet --disable-pip-version-check "rerun-sdk==$RERUN_VERSION"
  "$VENV/bin/rerun" analytics disable >/dev/null 2>&1 || true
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
