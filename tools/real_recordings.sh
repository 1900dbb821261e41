#!/usr/bin/env bash
# Issue 5 §3 on the SpectraQuest recordings (../shared/data/real/spectraquest_gfd):
# update the two-stage replica on the healthy 0 % recording (baseline from the
# other healthy ones), judge the update on the healthy recordings it was not
# fitted on, then diagnose every broken-tooth recording against it.
# Usage: tools/real_recordings.sh [DATA_DIR] [OUT_DIR]   (after tools/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
data="${1:-../shared/data/real/spectraquest_gfd}"
out="${2:-out/real}"
bin="${CARGO_TARGET_DIR:-$HOME/.cache/geartwin-target}/release/geartwin"
mkdir -p "$out"
checks=()
baseline=()
for f in "$data"/h30hz*.csv.gz; do
  case "$(basename "$f")" in
    h30hz0.csv.gz) ;;
    *) checks+=(--check "$f"); baseline+=(--baseline "$f") ;;
  esac
done
"$bin" update scenes/spectraquest_gfd.urdf "$data/h30hz0.csv.gz" "${checks[@]}" "${baseline[@]}" \
  --out "$out/updated.urdf" --plot "$out/mesh_harmonics.png"
for f in "$data"/b30hz*.csv.gz "$data"/h30hz*.csv.gz; do
  name="$(basename "$f" .csv.gz)"
  echo "== $name"
  "$bin" diagnose "$out/updated.urdf" "$f" --calibration "$out/updated.calibration.json" \
    --out "$out/diagnosis_$name" 2>/dev/null | head -3
done
