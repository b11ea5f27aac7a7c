"""The Python package's figures, each against a baseline measured in the same
run on the same machine (bash scripts/bench-python.sh):

1. one environment step at the 0.05 s control period, against Gymnasium's own
   Pendulum-v1, both made by gymnasium.make and stepped with the same
   pre-drawn actions (target: 3x Pendulum-v1's steps per second);
2. the native vector environment with 1,024 environments, env-steps per
   second (target: 1,000,000);
3. slewsway.simulate for 1000 s of the paper's crane against the command
   line's `simulate` of the same run (its process start, measured by a 0.01 s
   run, taken off) (target: within 10 %).
"""

import subprocess
import sys
import time

import gymnasium as gym
import numpy as np

import slewsway


def best(f, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def steps_per_second(env_id, n, **kwargs):
    env = gym.make(env_id, **kwargs)
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1, 1, (n,) + env.action_space.shape).astype(np.float32)

    def run():
        for a in actions:
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()

    return n / best(run, 3)


def main(cli):
    n = 20000
    ours = steps_per_second("slewsway/SlewingCrane-v0", n)
    pendulum = steps_per_second("Pendulum-v1", n)
    print(f"env step: slewsway/SlewingCrane-v0 {ours:,.0f} steps/s, Pendulum-v1 {pendulum:,.0f} steps/s: {ours / pendulum:.2f}x")

    venv = gym.make_vec("slewsway/SlewingCrane-v0", num_envs=1024, vectorization_mode="vector_entry_point")
    venv.reset(seed=0)
    steps = 100
    # A new action for every environment at every step (as an agent's).
    actions = np.random.default_rng(1).uniform(-1, 1, (steps, 1024, 3))
    t = best(lambda: [venv.step(a) for a in actions], 3)
    print(f"vector env: 1024 environments, {1024 * steps / t:,.0f} env-steps/s ({t / steps * 1e3:.2f} ms a step)")

    python = best(lambda: slewsway.simulate(duration=1000.0, dt=0.01))
    start = best(lambda: subprocess.run([cli, "simulate", "--duration", "0.01", "--out", "/dev/null"], check=True))
    whole = best(lambda: subprocess.run([cli, "simulate", "--duration", "1000", "--out", "/dev/null"], check=True))
    cli_in_process = whole - start
    print(f"simulate 1000 s of the paper's crane: Python {python * 1e3:.1f} ms, the command line {cli_in_process * 1e3:.1f} ms in process ({whole * 1e3:.1f} ms - {start * 1e3:.1f} ms to start): {python / cli_in_process:.2f}x")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "target/release/slewsway")
