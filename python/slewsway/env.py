"""``slewsway/SlewingCrane-v0``: the task mode as a Gymnasium environment.

Bring the payload into the task's zone and hold it there, its sway under the
threshold, for the task's hold time. A preset or scenario file chooses the
crane and the task (``task-tower`` unless given: a tower crane, 5 t a third of
a turn round to a 1 m landing zone); keywords are the parameter table's keys.
The crane is the exact model (slewsway's Gauss--Legendre integrator).

One step is one control period (``control_period``, 0.05 s unless given).

**Action**: ``Box(-1, 1, (3,))``, the slew's, the trolley's and the hoist's
rate deflections, the operator's command at the step's start; they pass
through the axes' rate limiters (no action exceeds an axis's speed or
acceleration), and one that would carry the hoist or the trolley past its
bound before the next step becomes 0.

**Observation** (``slewsway.OBSERVATION``, float64, boom axes: x1 the trailing
side, y1 radial outward, z up; SI units): slew angle and rate, trolley radius
and rate, cable length and rate; the payload's horizontal offset from below
the tip (the sensor's reading, with its noise and resolution, where the
payload is the measured body) and its velocity; the hook block's offset (the
sensor's reading; 0 without a hook block); and the zone's centre seen from the
payload (centre - payload).

**Reward** per step, with d the payload's distance from the zone's centre, d0
that distance at the reset, s the sway and sigma the task's threshold:
``T_c * (held - d/d0 - 0.1 s/sigma) + 10 * done``, where ``held`` is 1 while
the payload is in the zone swaying under sigma and ``done`` 1 when the hold
time is reached.

**Episode end**: ``terminated`` when the task is done (or the exact model
failed: ``info["failure"]``), ``truncated`` at ``time_limit`` s (120 unless
given).

**Randomisation**: ``randomize={"mass": r, "length": r, "wind_speed": V,
"sensor_noise": sigma}`` (at construction, or ``reset(options={"randomize":
...})``): at each reset the mass and the cable length scaled by 1 + u r (u
uniform in [-1, 1]), a mean wind uniform in [0, V] m/s, the sensor's noise
uniform in [0, sigma] m; drawn from the environment's own generator, seeded by
``reset(seed=...)``, so seeded resets repeat exactly.

``render_mode="rgb_array"``: the headless renderer's frame of the episode so
far (software Vulkan where there is no GPU), ``width`` x ``height`` px.
"""

import numpy as np
import gymnasium as gym
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _core

DEFAULT_PRESET = "task-tower"


def _spaces():
    observation = spaces.Box(-np.inf, np.inf, (len(_core.OBSERVATION),), np.float64)
    action = spaces.Box(-1.0, 1.0, (3,), np.float32)
    return observation, action


class _Seeding:
    """Gymnasium's seeding for the Rust side's own generator: a reset's
    seed reseeds it; the first reset without one draws a seed from the
    environment's ``np_random``; later ones let it go on. Options may
    change what the next resets draw (``{"randomize": {...}}``)."""

    _seeded = False

    def _core_seed(self, seed, options):
        if options and "randomize" in options:
            self._core.set_randomize(options["randomize"])
        if seed is not None:
            core_seed = seed
        elif not self._seeded:
            core_seed = int(self.np_random.integers(0, 2**63 - 1))
        else:
            core_seed = None  # the generator goes on
        self._seeded = True
        return core_seed


class SlewingCraneEnv(_Seeding, gym.Env):
    """The task mode, one crane (see the module's doc)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        preset=None,
        scenario=None,
        *,
        time_limit=120.0,
        randomize=None,
        render_mode=None,
        width=640,
        height=360,
        view=None,
        **params,
    ):
        if preset is None and scenario is None:
            preset = DEFAULT_PRESET
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r}: it must be None or 'rgb_array'")
        self._core = _core.Env(
            preset, scenario, time_limit=time_limit, seed=0, randomize=randomize, **params
        )
        self.observation_space, self.action_space = _spaces()
        self.render_mode = render_mode
        self._size = (width, height)
        self._view = view
        self.metadata = dict(self.metadata, render_fps=round(1.0 / self._core.period))

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        obs = self._core.reset(self._core_seed(seed, options))
        return obs, self._core.episode_info()

    def step(self, action):
        return self._core.step(action)

    def render(self):
        if self.render_mode == "rgb_array":
            return self._core.render(self._size[0], self._size[1], self._view)
        return None

    def commands(self):
        """The episode's commands so far: its ``[operator]`` track's entries
        ``(t, slew, trolley, hoist)``."""
        return self._core.commands()


class SlewingCraneVectorEnv(_Seeding, VectorEnv):
    """``num_envs`` task environments stepped together inside Rust (threads
    across the cores, one call per step, observations in one array), with
    Gymnasium's next-step autoreset. Environment i of ``reset(seed=s)`` is
    the single environment reset with seed s + i."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs=1,
        preset=None,
        scenario=None,
        *,
        time_limit=120.0,
        randomize=None,
        render_mode=None,
        **params,
    ):
        if preset is None and scenario is None:
            preset = DEFAULT_PRESET
        if render_mode is not None:
            raise ValueError("the vector environment does not render: make a single one to watch")
        self._core = _core.VecEnv(
            num_envs, preset, scenario, time_limit=time_limit, seed=0, randomize=randomize, **params
        )
        self.num_envs = num_envs
        self.single_observation_space, self.single_action_space = _spaces()
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.render_mode = None

    def reset(self, *, seed=None, options=None):
        if isinstance(seed, (list, tuple)):
            raise ValueError("give one seed: environment i is seeded seed + i")
        super().reset(seed=seed)
        return self._core.reset(self._core_seed(seed, options)), {}

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 3)
        obs, rewards, terminations, truncations, _ = self._core.step(actions)
        return obs, rewards, terminations, truncations, {}

    def env_info(self, i):
        """Environment ``i``'s info dict (as the single environment's)."""
        return self._core.info(i)
