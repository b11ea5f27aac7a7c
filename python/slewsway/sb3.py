"""The native vector environment as a Stable-Baselines3 ``VecEnv`` (an optional
extra: ``pip install "./python[rl]"``), for SB3's algorithms::

    from stable_baselines3 import PPO
    from slewsway.sb3 import SlewingCraneSB3

    model = PPO("MlpPolicy", SlewingCraneSB3(num_envs=16, seed=0), n_steps=256)
    model.learn(200_000)

SB3 resets an environment in the step its episode ends (the observation
returned is the new episode's first; the ended one's last is in
``infos[i]["terminal_observation"]``): the Rust side does so
(``autoreset="same-step"``). Environment i of the first reset is seeded
``seed + i``. The task, spaces and reward are ``slewsway.env``'s.
"""

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from . import _core
from .env import DEFAULT_PRESET, _spaces


class SlewingCraneSB3(VecEnv):
    def __init__(self, num_envs=8, preset=None, scenario=None, *, seed=0, time_limit=120.0,
                 randomize=None, **params):
        if preset is None and scenario is None:
            preset = DEFAULT_PRESET
        self._core = _core.VecEnv(num_envs, preset, scenario, time_limit=time_limit, seed=seed,
                                  randomize=randomize, autoreset="same-step", **params)
        self._seed = seed
        self._actions = None
        self.render_mode = None
        observation, action = _spaces()
        super().__init__(num_envs, observation, action)

    def reset(self):
        seed, self._seed = self._seed, None
        return self._core.reset(seed)

    def step_async(self, actions):
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 3)

    def step_wait(self):
        obs, rewards, terminated, truncated, last = self._core.step(self._actions)
        dones = terminated | truncated
        infos = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(dones):
            infos[i]["terminal_observation"] = last[i]
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        return obs, rewards.astype(np.float32), dones, infos

    def close(self):
        pass

    def get_attr(self, attr_name, indices=None):
        return [getattr(self, attr_name)] * len(self._indices(indices))

    def set_attr(self, attr_name, value, indices=None):
        setattr(self, attr_name, value)

    def env_method(self, method_name, *args, indices=None, **kwargs):
        raise AttributeError(f"the native environments have no method {method_name!r}")

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(self._indices(indices))

    def _indices(self, indices):
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, int):
            return [indices]
        return indices
