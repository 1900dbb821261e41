#!/usr/bin/env bash
# Issue 3 benchmark: geartwin's lumped6 for rig A against the SciPy reference
# (tools/lumped6_scipy.py) on the same work: 0.1 s of settling from the static
# equilibrium, then 1 s of rig time sampled at 25.6 kHz, rtol 1e-6, atol 1e-12.
# Builds the bench in release, runs both, compares the outputs (RMS of the
# difference over RMS of the signal for dte, mesh_force and acc_y, acc_y with
# its mean removed), prints the wall times and the speed ratio (target 300x),
# and the lumped18 (20 slices) timing. Exits non-zero when an RMS difference
# exceeds 1 %.
#
#   tools/bench_lumped6.sh [--python PY] [--runs N] [--keep DIR]
#
# PY needs numpy and scipy (default $PYTHON, else python3); one-time venv:
#   python3 -m venv /tmp/scipyvenv && /tmp/scipyvenv/bin/pip install numpy scipy
set -euo pipefail
cd "$(dirname "$0")/.."

PY="${PYTHON:-python3}"
RUNS=5
KEEP=""
while [ $# -gt 0 ]; do
  case "$1" in
    --python) PY="$2"; shift 2 ;;
    --runs) RUNS="$2"; shift 2 ;;
    --keep) KEEP="$2"; shift 2 ;;
    *) echo "usage: $0 [--python PY] [--runs N] [--keep DIR]" >&2; exit 2 ;;
  esac
done
if ! "$PY" -c "import numpy, scipy" 2>/dev/null; then
  echo "bench_lumped6: $PY lacks numpy/scipy; make a venv:" >&2
  echo "  python3 -m venv /tmp/scipyvenv && /tmp/scipyvenv/bin/pip install numpy scipy" >&2
  echo "  then: $0 --python /tmp/scipyvenv/bin/python" >&2
  exit 2
fi

export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/geartwin-target}"
if [ -n "$KEEP" ]; then
  WORK="$KEEP"; mkdir -p "$WORK"
else
  WORK="$(mktemp -d)"; trap 'rm -rf "$WORK"' EXIT
fi

echo "building (release) ..."
cargo build --release --quiet --bin geartwin

# The pair-resolved TVMS of one mesh period: the reference's stiffness source.
"$CARGO_TARGET_DIR/release/geartwin" tvms scenes/rig_a.urdf --span mesh --steps 20000 --out "$WORK/tvms.csv" >/dev/null

echo "geartwin lumped6 ($RUNS runs) and lumped18 ..."
cargo bench --quiet --bench lumped6 -- --out "$WORK/geartwin.csv" --out-rk4 "$WORK/geartwin_rk4.csv" --runs "$RUNS" | tee "$WORK/geartwin.json"
echo "SciPy reference (one run, about a minute) ..."
"$PY" tools/lumped6_scipy.py --tvms "$WORK/tvms.csv" --out "$WORK/scipy.csv" | tee "$WORK/scipy.json"

"$PY" - "$WORK" <<'EOF'
import json, pathlib, sys
import numpy as np

work = pathlib.Path(sys.argv[1])
runs = [json.loads(l) for l in (work / "geartwin.json").read_text().splitlines() if l.startswith("{")]
rust = next(r for r in runs if r["model"].startswith("lumped6 (geartwin Dopri5"))
l18 = next((r for r in runs if r["model"].startswith("lumped18")), None)
ref = json.loads((work / "scipy.json").read_text().splitlines()[-1])
b = np.genfromtxt(work / "scipy.csv", delimiter=",", names=True)
LIMIT = 0.01
worst = {}
for label, fname in [("Dopri5", "geartwin.csv"), ("RK4", "geartwin_rk4.csv")]:
    a = np.genfromtxt(work / fname, delimiter=",", names=True)
    if a.shape != b.shape or np.max(np.abs(a["time_s"] - b["time_s"])) > 1e-12:
        sys.exit(f"sample grids differ: {a.shape} vs {b.shape}")
    worst[label] = 0.0
    print(f"\ngeartwin {label} vs SciPy RK45")
    print(f"{'channel':<12}{'RMS signal':>14}{'RMS diff':>14}{'rel':>11}{'rel (AC)':>11}")
    for name, demean in [("dte", False), ("mesh_force", False), ("acc_y", True)]:
        x, y = a[name], b[name]
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            sys.exit(f"{name}: non-finite samples")
        xa, ya = x - x.mean(), y - y.mean()
        sx, sy = (xa, ya) if demean else (x, y)
        level = np.sqrt(np.mean(sx**2))
        diff = np.sqrt(np.mean((sx - sy) ** 2))
        ac = np.sqrt(np.mean((xa - ya) ** 2)) / np.sqrt(np.mean(xa**2))
        rel = diff / level
        worst[label] = max(worst[label], rel)
        print(f"{name:<12}{level:>14.6e}{diff:>14.6e}{rel:>11.3e}{ac:>11.3e}")
    print(f"acc_x: max |geartwin| {np.max(np.abs(a['acc_x'])):.3e}, max |SciPy| {np.max(np.abs(b['acc_x'])):.3e} m/s^2")
rk4 = next(r for r in runs if r["model"].startswith("lumped6 (geartwin RK4"))
print(f"\nwall time, 0.1 s settling + 1 s at 25.6 kHz (static equilibrium to last sample):")
print(f"  SciPy RK45        {ref['simulate_s']:.2f} s ({ref['rhs_evals']} rhs)")
for label, r in [("Dopri5", rust), ("RK4", rk4)]:
    ratio = ref["simulate_s"] / r["simulate_s"]
    ok = "within 1 %" if worst[label] <= LIMIT else "NOT within 1 %"
    print(f"  geartwin {label:<7} {r['simulate_s']:.4f} s median of {len(r['runs_s'])} "
          f"({r['steps']} steps, {r['rhs_evals']} rhs): {ratio:.0f}x, RMS difference {worst[label]:.2e} ({ok}); "
          f"target >= 300x {'met' if ratio >= 300 else 'NOT met'}")
ext = next((r for r in runs if r["model"].startswith("lumped6 extended contact")), None)
if ext:
    print(f"  geartwin lumped6 with extended contact (the default; not the SciPy model)  {ext['simulate_s']:.4f} s "
          f"median of {len(ext['runs_s'])} ({ext['steps']} steps, {ext['rhs_evals']} rhs): "
          f"{ref['simulate_s'] / ext['simulate_s']:.0f}x the SciPy run of the conjugate model")
if l18:
    print(f"  geartwin lumped18, 20 slices  {l18['simulate_s']:.3f} s median of {len(l18['runs_s'])} "
          f"({l18['steps']} steps, {l18['rhs_evals']} rhs)")
worst = worst["Dopri5"]
if worst > LIMIT:
    sys.exit(f"FAIL: RMS difference {worst:.3%} exceeds {LIMIT:.0%}")
print(f"PASS: largest RMS difference {worst:.2e} (limit {LIMIT:.0%})")
EOF
