#!/usr/bin/env bash
# The nonlinear model against scipy's solve_ivp DOP853 (rtol 1e-10, atol 1e-12)
# on the same problem (paper preset, 1000 s), measured in one run.
# Needs python3 with scipy (pip install scipy).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo bench --bench nonlinear 2>&1 | grep -E "paper_1000s|time:|thrpt:" || true
scipy_json=$(python3 benches/scipy_reference.py --repeat 3)
echo "scipy DOP853: $scipy_json"
python3 - "$scipy_json" <<'PY'
import json, sys, pathlib
scipy = json.loads(sys.argv[1])
root = pathlib.Path("target/criterion/nonlinear")
ref = json.loads((root / "reference_end.json").read_text())  # slewsway at step/16, written by the bench
err = sum((a - b) ** 2 for a, b in zip(scipy["final_payload_in_boom"], ref)) ** 0.5
print(f"scipy: {scipy['seconds']*1e3:.1f} ms, {scipy['nfev']} RHS evaluations, "
      f"Jacobi drift {scipy['jacobi_drift']:.2e} m²/s², position error at 1000 s {err:.2e} m")
for name in ("paper_1000s", "paper_1000s_half_step"):
    est = root / name / "new/estimates.json"
    ns = json.loads(est.read_text())["mean"]["point_estimate"]
    print(f"slewsway {name}: {ns/1e6:.2f} ms -> {scipy['seconds']*1e9/ns:.0f}x faster than scipy")
PY
