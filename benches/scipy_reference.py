#!/usr/bin/env python3
"""The scipy side of the nonlinear-model benchmark (benches/nonlinear.rs).

Same problem, same formulation: the paper's crane (R = 0.492 m, l = 0.825 m,
T = 30 s, g = 9.81 m/s^2), uniform slew, payload at rest in the inertial frame
at t = 0, state (u, Omega) in boom axes (see src/physics/nonlinear.rs), 1000 s,
integrated by solve_ivp DOP853 at rtol 1e-10, atol 1e-12.

Prints one JSON line: wall time (best of --repeat), RHS evaluations, steps,
the largest |E_J - E_J(0)| over the accepted steps (m^2/s^2) and the final
payload position in the boom frame (x1, y1, z1), m.

Needs numpy and scipy (pip install scipy).
"""
import argparse
import json
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

R, L, G = 0.492, 0.825, 9.81
OMEGA = 2.0 * math.pi / 30.0
T_END = 1000.0


def rhs(_t, y):
    ux, uy, uz, wx, wy, wz = y
    # u' = Omega x u
    dux = wy * uz - wz * uy
    duy = wz * ux - wx * uz
    duz = wx * uy - wy * ux
    # a / l: gravity, centrifugal and Coriolis in the boom frame (v / l = Omega x u)
    w2 = OMEGA * OMEGA
    ax = w2 * ux + 2.0 * OMEGA * duy
    ay = w2 * (R / L + uy) - 2.0 * OMEGA * dux
    az = -G / L
    # Omega' = u x a / l
    return [dux, duy, duz, uy * az - uz * ay, uz * ax - ux * az, ux * ay - uy * ax]


def jacobi(y):
    ux, uy, uz, wx, wy, wz = y
    vx = L * (wy * uz - wz * uy)
    vy = L * (wz * ux - wx * uz)
    vz = L * (wx * uy - wy * ux)
    px, py, pz = L * ux, R + L * uy, L * uz
    return 0.5 * (vx * vx + vy * vy + vz * vz) + G * pz - 0.5 * OMEGA**2 * (px * px + py * py)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    y0 = [0.0, 0.0, -1.0, 0.0, -OMEGA * R / L, 0.0]
    best = math.inf
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, T_END), y0, method="DOP853", rtol=1e-10, atol=1e-12)
        best = min(best, time.perf_counter() - t0)
    e0 = jacobi(y0)
    drift = float(np.max(np.abs([jacobi(sol.y[:, i]) - e0 for i in range(sol.y.shape[1])])))
    length_err = float(np.max(np.abs(np.linalg.norm(sol.y[:3], axis=0) - 1.0)) * L)
    u = sol.y[:3, -1]
    print(
        json.dumps(
            {
                "seconds": best,
                "nfev": int(sol.nfev),
                "steps": int(sol.t.size - 1),
                "jacobi_drift": drift,
                "cable_length_error": length_err,
                "final_payload_in_boom": [L * u[0], L * u[1], L * (1.0 + u[2])],
            }
        )
    )


if __name__ == "__main__":
    main()
