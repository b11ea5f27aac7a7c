#!/usr/bin/env bash
# The exact model's speed ratios, each from one run of `cargo bench --bench
# nonlinear` (criterion means): slewsway against the compiled peer
# (ode_solvers' Dop853 at the tolerance that gives slewsway's Jacobi drift),
# the driven boom with hoisting against the plain paper crane per simulated
# second, and the hook block's and the wind's cost on tower-crane-wind.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo bench --bench nonlinear -- 'peer|machine|hook_wind' 2>&1 | grep -E "^(peer|machine|plain|driven|hook_wind|single|double)|time:|position error" || true
cargo bench --bench shaping 2>&1 | grep -E "^(shaping|boom)|time:" || true
cargo bench --bench control 2>&1 | grep -E "^(control|steps)|time:" || true
python3 - <<'PY'
import json, pathlib
root = pathlib.Path("target/criterion")
def mean(group, name):
    # criterion keeps "a/b" as a directory a/b or, in newer versions, a_b
    path = root / group / name / "new/estimates.json"
    if not path.exists():
        path = root / group / name.replace("/", "_") / "new/estimates.json"
    return json.loads(path.read_text())["mean"]["point_estimate"]
peer, ours = mean("peer", "ode_solvers_dop853_1000s"), mean("peer", "slewsway_1000s")
loose = mean("peer", "ode_solvers_dop853_rtol_1e-10_1000s")
print(f"compiled peer: ode_solvers Dop853 at its drift floor {peer/1e6:.2f} ms, slewsway {ours/1e6:.2f} ms -> slewsway {peer/ours:.1f}x faster")
print(f"               (Dop853 at rtol 1e-10, 100x slewsway's drift: {loose/1e6:.2f} ms, {loose/ours:.1f}x)")
plain, driven = mean("machine", "plain_100s"), mean("machine", "driven_hoist_100s")
general = mean("machine", "plain_general_step_100s")
still, windy = mean("hook_wind", "single_still_120s"), mean("hook_wind", "single_wind_120s")
double_still, double_windy = mean("hook_wind", "double_still_120s"), mean("hook_wind", "double_wind_120s")
print(f"hook_wind (tower-crane-wind, 120 s): single {still/1e6:.2f} ms in still air, {windy/1e6:.2f} ms in the wind "
      f"({windy/still:.2f}x); double {double_still/1e6:.2f} ms ({double_still/still:.2f}x the single), "
      f"{double_windy/1e6:.2f} ms in the wind ({double_windy/double_still:.2f}x)")
print(f"machine: plain {plain/1e6:.2f} ms, driven + hoist {driven/1e6:.2f} ms per 100 s -> {driven/plain:.2f}x the plain cost")
print(f"         (the general step on the plain crane: {general/1e6:.2f} ms, {general/plain:.2f}x; "
      f"driven + hoist over that: {driven/general:.2f}x)")
for case in ("paper_1000s", "driven_hoist_100s"):
    peer, ours = mean("peer_position", f"{case}/ode_solvers_dop853"), mean("peer_position", f"{case}/slewsway")
    print(f"peer at equal position error, {case}: Dop853 {peer/1e6:.2f} ms, slewsway {ours/1e6:.2f} ms -> {peer/ours:.1f}x")
for case in ("boom5_cable10", "boom20_cable30"):
    one = mean("shaping", f"{case}/one_simulation")
    design = mean("shaping", f"{case}/exact_design")
    curve = mean("shaping", f"{case}/zvd_curve_256")
    print(f"shaping {case}: one simulation {one/1e3:.1f} us; exact design {design/1e6:.2f} ms "
          f"({design/one:.0f} simulations); 256-point ZVD curve {curve/1e6:.1f} ms ({curve/one:.0f} simulations)")
open_loop = mean("control", "open_loop")
general = mean("control", "open_loop_general_step")
for case in ("pd_20hz", "lqr_20hz", "lqr_20hz_camera"):
    t = mean("control", case)
    print(f"control {case}: {t/1e6:.2f} ms per 40 s -> {t/open_loop:.2f}x the open loop "
          f"({open_loop/1e6:.2f} ms, paper's step), {t/general:.2f}x it on the general step ({general/1e6:.2f} ms)")
grid_open = mean("control", "open_loop_grid_100hz")
grid_general = mean("control", "open_loop_general_step_grid_100hz")
grid_lqr = mean("control", "lqr_20hz_grid_100hz")
print(f"control on the 0.01 s grid: LQR {grid_lqr/1e6:.2f} ms -> {grid_lqr/grid_open:.2f}x the open loop "
      f"({grid_open/1e6:.2f} ms), {grid_lqr/grid_general:.2f}x it on the general step ({grid_general/1e6:.2f} ms)")
zvd_open = mean("control", "zvd_open_loop")
zvd_lqr = mean("control", "zvd_lqr_20hz")
print(f"control on ZVD: LQR {zvd_lqr/1e6:.2f} ms per 51 s -> {zvd_lqr/zvd_open:.2f}x ZVD open loop "
      f"({zvd_open/1e6:.2f} ms); unshaped LQR over unshaped open loop {mean('control', 'lqr_20hz')/open_loop:.2f}x")
PY
