"""The Gymnasium environment: the checker passes, seeded resets repeat, the
native vector environment is N single ones, and the reward means something
(a PD policy scores clearly above a random one)."""

import math

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import slewsway  # noqa: E402,F401  (registers the environment)
from slewsway.env import SlewingCraneEnv  # noqa: E402

ID = "slewsway/SlewingCrane-v0"
RANDOM = {"mass": 0.3, "length": 0.2, "wind_speed": 6.0, "sensor_noise": 0.05}


def test_the_environment_checker_passes():
    env = gym.make(ID, render_mode="rgb_array", width=64, height=48)
    check_env(env.unwrapped, skip_render_check=False)
    frame = env.unwrapped.render()
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8


def run(env, actions, seed):
    obs, info0 = env.reset(seed=seed)
    out = [obs]
    rewards = []
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out.append(obs)
        rewards.append(r)
        if term or trunc:
            break
    return np.array(out), np.array(rewards), info0


def test_seeded_resets_repeat_exactly_and_randomise_the_crane():
    env = gym.make(ID, randomize=RANDOM)
    actions = np.random.default_rng(1).uniform(-1, 1, (200, 3)).astype(np.float32)
    a = run(env, actions, seed=42)
    b = run(env, actions, seed=42)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert a[2]["mass"] == b[2]["mass"] and a[2]["wind_speed"] == b[2]["wind_speed"]
    c = run(env, actions, seed=43)
    assert c[2]["mass"] != a[2]["mass"]
    masses = set()
    for s in range(20):
        _, info = env.reset(seed=s)
        masses.add(info["mass"])
        assert 3500 <= info["mass"] <= 6500 and 0 <= info["wind_speed"] <= 6.0
    assert len(masses) == 20
    # Options change what later resets draw.
    _, info = env.reset(seed=1, options={"randomize": {"mass": 0.0}})
    assert info["mass"] == 5000.0
    with pytest.raises(ValueError, match="randomize mass"):
        env.reset(options={"randomize": {"mass": 2.0}})


def test_the_vector_environment_is_n_single_ones_with_next_step_autoreset():
    n, seed = 4, 7
    venv = gym.make_vec(ID, num_envs=n, vectorization_mode="vector_entry_point",
                        time_limit=3.0, randomize=RANDOM)
    singles = [SlewingCraneEnv(time_limit=3.0, randomize=RANDOM) for _ in range(n)]
    rng = np.random.default_rng(5)
    obs, _ = venv.reset(seed=seed)
    single_obs = [e.reset(seed=seed + i)[0] for i, e in enumerate(singles)]
    assert np.array_equal(obs, np.array(single_obs))
    ended = [False] * n
    resets = 0
    for step in range(150):  # 7.5 s: two autoresets each
        actions = rng.uniform(-1, 1, (n, 3))
        obs, rewards, term, trunc, _ = venv.step(actions)
        for i, e in enumerate(singles):
            if ended[i]:
                o, _ = e.reset()
                r, te, tr = 0.0, False, False
                resets += 1
            else:
                o, r, te, tr, _ = e.step(actions[i])
            ended[i] = te or tr
            assert np.array_equal(obs[i], o), (step, i)
            assert rewards[i] == r and term[i] == te and trunc[i] == tr, (step, i)
    assert resets >= 2 * n


def pd_policy(obs):
    """Each axis toward the zone (full rate while far, in proportion near),
    and the tip moved toward the load's offset to damp its sway (the PD's
    g_p = sqrt(g/l) m/s per metre)."""
    R, l = obs[2], obs[4]
    xp, yp = obs[6], obs[7]
    tx, ty, tz = obs[12], obs[13], obs[14]
    # The zone's centre from the slewing axis, boom axes (x1 the trailing
    # side: a zone ahead of the boom is at -x1).
    cx, cy = xp + tx, R + yp + ty
    ahead = math.atan2(-cx, cy)
    out = math.hypot(cx, cy) - R
    gp = math.sqrt(9.81 / l)
    slew = ahead / 0.5 - gp * xp / (R * 0.06)
    trolley = out / 3.0 + gp * yp / 1.0
    hoist = -tz / 1.0
    return np.clip(np.array([slew, trolley, hoist]), -1, 1).astype(np.float32)


def episode_return(env, policy, seed):
    obs, _ = env.reset(seed=seed)
    total = 0.0
    while True:
        obs, r, term, trunc, info = env.step(policy(obs))
        total += r
        if term or trunc:
            return total, info


def test_a_pd_policy_scores_clearly_higher_than_a_random_one():
    env = gym.make(ID, time_limit=120.0)
    rng = np.random.default_rng(0)
    random_returns = [episode_return(env, lambda o: rng.uniform(-1, 1, 3).astype(np.float32), s)[0]
                      for s in range(2)]
    pd = [episode_return(env, pd_policy, s) for s in range(2)]
    pd_returns = [r for r, _ in pd]
    assert min(pd_returns) > max(random_returns) + 50.0, (pd_returns, random_returns)
    # The PD does the task: the load in the zone, still, for the hold time.
    assert all(info["done_time"] is not None for _, info in pd), [info for _, info in pd]


def test_same_step_autoreset_for_stable_baselines3():
    """SB3's convention: the step that ends an episode returns the new
    episode's first observation, the ended one's last aside."""
    from slewsway import _core

    n = 3
    core = _core.VecEnv(n, "task-tower", time_limit=1.0, seed=11, autoreset="same-step")
    singles = [SlewingCraneEnv(time_limit=1.0) for _ in range(n)]
    obs = core.reset(11)
    for i, e in enumerate(singles):
        assert np.array_equal(obs[i], e.reset(seed=11 + i)[0])
    rng = np.random.default_rng(3)
    ends = 0
    for step in range(45):  # 2.25 s: two episode ends each
        actions = rng.uniform(-1, 1, (n, 3))
        obs, rewards, term, trunc, last = core.step(actions)
        for i, e in enumerate(singles):
            o, r, te, tr, _ = e.step(actions[i])
            assert rewards[i] == r and term[i] == te and trunc[i] == tr
            if te or tr:
                ends += 1
                assert np.array_equal(last[i], o)
                o, _ = e.reset()
            else:
                assert np.isnan(last[i]).all()
            assert np.array_equal(obs[i], o), (step, i)
    assert ends == 2 * n


def test_stable_baselines3_takes_the_native_vector_environment():
    pytest.importorskip("stable_baselines3")
    from slewsway.sb3 import SlewingCraneSB3

    venv = SlewingCraneSB3(num_envs=2, seed=0, time_limit=0.5)
    obs = venv.reset()
    assert obs.shape == (2, 15)
    seen = 0
    for _ in range(10):  # the episodes end at the 10th step (0.5 s)
        obs, rewards, dones, infos = venv.step(np.zeros((2, 3)))
        for done, info in zip(dones, infos):
            if done:
                seen += 1
                assert info["terminal_observation"].shape == (15,)
                assert info["TimeLimit.truncated"]
    assert seen == 2
