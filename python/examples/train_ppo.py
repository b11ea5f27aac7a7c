"""Stable-Baselines3 PPO on slewsway's native vector environment (the task
mode of the task-tower crane), then the trained policy against the random
one on the same seeds.

    pip install "./python[rl]"
    python python/examples/train_ppo.py [TIMESTEPS]
"""

import sys

import numpy as np
import gymnasium as gym
from stable_baselines3 import PPO

import slewsway  # noqa: F401  (registers slewsway/SlewingCrane-v0)
from slewsway.sb3 import SlewingCraneSB3

steps = int(sys.argv[1]) if len(sys.argv) > 1 else 200_000
venv = SlewingCraneSB3(num_envs=16, seed=0, time_limit=60.0)
model = PPO("MlpPolicy", venv, n_steps=256, batch_size=1024, gamma=0.995, verbose=1, seed=0)
model.learn(total_timesteps=steps)

env = gym.make("slewsway/SlewingCrane-v0", time_limit=60.0)
for name, act in [("PPO", lambda o: model.predict(o, deterministic=True)[0]),
                  ("random", lambda o: env.action_space.sample())]:
    returns = []
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        total, done = 0.0, False
        while not done:
            obs, r, term, trunc, info = env.step(act(obs))
            total, done = total + r, term or trunc
        returns.append(total)
    print(f"{name}: mean return {np.mean(returns):.1f} over 5 episodes")
