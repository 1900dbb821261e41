#!/usr/bin/env bash
# Issue 5 §5, "recordings of rig A made by models that are not geartwin's":
# writes rig A recordings with tools/foreign_rig_a.py (a seed-000-style 6-DOF
# model in SciPy on ROSS 3.0's tooth-pair stiffness, nothing of geartwin's),
# diagnoses each with `geartwin diagnose scenes/rig_a.urdf` and prints what was
# found beside the truth in the sidecar.
#
# Usage: tools/foreign_recordings.sh [OUT_DIR] [--physical-roll] [--damping-follows-k] [--point-samples] [CASE ...]   (after tools/setup.sh)
#   --physical-roll, --damping-follows-k, --point-samples: variants of the generator (tools/foreign_rig_a.py)
# Time: about 2.5 min per case to generate (SciPy RK45) and under 1 min to diagnose.
# One-time: a venv with ROSS (offline PyPI registry), /tmp/rossvenv by default.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/foreign}"
shift || true
gen_args=()
cases=()
for a in "$@"; do
  case "$a" in
    --physical-roll | --damping-follows-k | --point-samples) gen_args+=("$a") ;;
    *) cases+=(--case "$a") ;;
  esac
done
venv="${ROSS_VENV:-/tmp/rossvenv}"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import ross, scipy" >/dev/null 2>&1; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q --only-binary=:all: --ignore-requires-python \
    ross-rotordynamics==3.0.0 "pint<0.25" "numpy<2.4" "scipy<1.17"
fi
bin="${CARGO_TARGET_DIR:-$HOME/.cache/geartwin-target}/release/geartwin"
mkdir -p "$out"
"$venv/bin/python" tools/ross_tvms.py --pair rig_a_23_84 --csv-dir "$out" >/dev/null 2>&1
"$venv/bin/python" tools/foreign_rig_a.py --pair "$out/rig_a_23_84_pair.csv" --out-dir "$out/recordings" \
  "${gen_args[@]}" "${cases[@]}"
for f in "$out"/recordings/*.csv; do
  name="$(basename "$f" .csv)"
  echo "== $name: truth $(python3 -c "import json,sys; print(json.dumps(json.load(open(sys.argv[1]))['truth']['effects']))" "${f%.csv}.json")"
  "$bin" diagnose scenes/rig_a.urdf "$f" --out "$out/diagnosis_$name" 2>/dev/null | grep -v '^wrote'
done
