"""Rh1Walk-v0: Gymnasium/SB3 conformance, determinism, rewards, termination, bad input, and the
native vector env against single envs."""

from __future__ import annotations

import re
import warnings

import gymnasium as gym
import numpy as np
import pytest

import rh1_env
from rh1_env.core import OBS_LAYOUT, OBS_SIZE, EnvConfigError
from rh1_env.vector_env import Rh1WalkVectorEnv, SB3VecEnv

SHORT = {"n_steps": [4, 4], "step_length": [0.08, 0.12], "turn_per_step": [-0.05, 0.05]}


def make(**kw) -> gym.Env:
    return gym.make("Rh1Walk-v0", gait_ranges=SHORT, **kw)


def rollout(env: gym.Env, seed: int, policy, steps: int = 10_000):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out, ret = [obs], 0.0
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(policy(rng, obs))
        out.append(obs)
        ret += r
        if term or trunc:
            break
    return np.array(out), ret, term, trunc, info


def zero(rng, obs):
    return np.zeros(21)


def random(rng, obs):
    return rng.uniform(-1, 1, 21)


def test_registered_spaces_and_observation_table() -> None:
    env = make()
    assert env.spec.id == "Rh1Walk-v0" and env.spec.max_episode_steps == rh1_env.MAX_EPISODE_STEPS
    assert env.action_space.shape == (21,) and env.action_space.dtype == np.float32
    assert env.observation_space.shape == (OBS_SIZE,) == (104,)
    obs, _ = env.reset(seed=0)
    assert obs.dtype == np.float32 and obs.shape == (104,)
    s = env.unwrapped.observation_structure
    assert sum(sl.stop - sl.start for sl in s.values()) == OBS_SIZE and list(s) == [n for n, _, _ in OBS_LAYOUT]
    # gravity points down in a level pelvis; the first reference joint angles are the start pose
    np.testing.assert_allclose(obs[s["gravity"]], [0, 0, -1], atol=1e-3)
    np.testing.assert_allclose(obs[s["ref_joint_pos"]], env.unwrapped.reference.q[0, 7:], atol=1e-6)
    assert 0.6 < obs[s["base_height"]][0] < 0.7
    for _ in range(10):  # 0.2 s later the robot stands on its feet with its weight on the floor
        obs = env.step(np.zeros(21))[0]
    assert abs(obs[s["foot_force"]].sum() - 1.0) < 0.05


def test_gymnasium_and_sb3_env_checkers_pass() -> None:
    """Gymnasium's and stable-baselines3's env checkers accept the env and report nothing: they raise on a hard
    failure but only warn on most (an observation outside its space or of another dtype, a non-bool terminated,
    a reset that ignores its seed, ...), so every warning is recorded and the only ones allowed are Gymnasium's
    two notices that the observation space is unbounded, which it is (obs has no finite bounds)."""
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env, sb3_env = make().unwrapped, rh1_env.Rh1WalkEnv(gait_ranges=SHORT)
    assert np.all(np.isinf(env.observation_space.low)) and np.all(np.isinf(env.observation_space.high))
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=True)
        sb3_check_env(sb3_env, warn=True)
    unbounded = re.compile(r"A Box observation space (minimum|maximum) value is (-)?infinity")
    others = [str(w.message) for w in seen if not unbounded.search(str(w.message))]
    assert others == [], others
    assert len(seen) == 2  # the two notices: the checkers ran their checks


def test_same_seed_same_episode_bit_for_bit() -> None:
    a = rollout(make(), 3, random, steps=60)
    b = rollout(make(), 3, random, steps=60)
    np.testing.assert_array_equal(a[0], b[0])
    assert a[1] == b[1]
    c = rollout(make(), 4, random, steps=60)
    assert not np.array_equal(a[0][0], c[0][0])


def test_zero_action_walks_the_reference_and_beats_a_random_policy() -> None:
    env = make()
    zero_returns, random_returns = [], []
    for seed in range(3):
        _, ret, term, trunc, info = rollout(env, seed, zero)
        assert trunc and not term, info
        zero_returns.append(ret)
        random_returns.append(rollout(env, seed, random)[1])
    assert min(zero_returns) > 5 * max(random_returns), (zero_returns, random_returns)


def test_a_fall_terminates_and_is_not_truncated() -> None:
    env = make(action_mode="torque")
    _, _, term, trunc, info = rollout(env, 0, zero)
    assert term and not trunc and info["fallen"] and not info["diverged"]
    assert info["reward_alive"] == 0.0


def test_reset_options_choose_the_gait() -> None:
    env = make()
    _, info = env.reset(seed=0, options={"gait": {"n_steps": 3, "step_length": 0.1, "turn_per_step": 0.0}})
    g = env.unwrapped.reference.params
    assert (g.n_steps, g.step_length, g.turn_per_step) == (3, 0.1, 0.0) and info["gait"] == g


def test_bad_actions_and_config_fields_are_named() -> None:
    env = make()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must have shape \(21,\)"):
        env.step(np.zeros(20))
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.full(21, np.nan))
    env.reset(seed=0)
    a = env.step(np.full(21, 5.0))
    env.reset(seed=0)
    b = env.step(np.full(21, 1.0))
    np.testing.assert_array_equal(a[0], b[0])  # clipped to the box
    for kwargs, message in [
        ({"action_mode": "velocity"}, "action_mode must be one of"),
        ({"reward_weights": {"speed": 1.0}}, r"reward.speed: unknown term"),
        ({"gait_ranges": {"step_length": [0.2, 0.1]}}, r"gait.step_length: high"),
        ({"control_frequency": 0}, "control_frequency must be"),
        ({"kp_legs": 1.0}, r"unknown argument\(s\) \['kp_legs'\]"),
    ]:
        with pytest.raises(EnvConfigError, match=message):
            gym.make("Rh1Walk-v0", **kwargs)


def test_native_vector_env_equals_single_envs_with_the_same_seeds() -> None:
    N, steps = 3, 150
    venv = gym.make_vec("Rh1Walk-v0", num_envs=N, vectorization_mode="vector_entry_point", gait_ranges=SHORT)
    assert isinstance(venv, Rh1WalkVectorEnv) and venv.metadata["autoreset_mode"].value == "NextStep"
    rng = np.random.default_rng(0)
    actions = rng.uniform(-0.6, 0.6, (steps, N, 21))  # strong enough that episodes end and restart
    obs0, _ = venv.reset(seed=100)
    vec = [venv.step(actions[t]) for t in range(steps)]
    ended = sum(int((v[2] | v[3]).sum()) for v in vec)
    assert ended >= 1
    for i in range(N):
        env = make()
        obs, _ = env.reset(seed=100 + i)
        np.testing.assert_array_equal(obs, obs0[i])
        done = False
        for t in range(steps):
            if done:  # NextStep autoreset: this step returns the reset observation, reward 0
                obs, _ = env.reset()
                r, term, trunc, done = 0.0, False, False, False
            else:
                obs, r, term, trunc, _ = env.step(actions[t, i])
                done = term or trunc
            o, rv, tv, trv, _ = vec[t]
            np.testing.assert_array_equal(obs, o[i])
            assert (r, term, trunc) == (rv[i], tv[i], trv[i])


def test_vector_env_time_limit_and_same_step_mode() -> None:
    venv = Rh1WalkVectorEnv(2, max_episode_steps=5, autoreset_mode="SameStep", gait_ranges=SHORT)
    venv.reset(seed=0)
    for _ in range(4):
        _, _, term, trunc, info = venv.step(np.zeros((2, 21)))
        assert not (term | trunc).any()
    obs, _, term, trunc, info = venv.step(np.zeros((2, 21)))
    assert trunc.all() and not term.any() and info["_final_obs"].all()
    assert not np.array_equal(obs, info["final_obs"])  # obs is already the next episode's first
    with pytest.raises(ValueError, match=r"action must have shape \(2, 21\)"):
        venv.step(np.zeros(21))


def test_sb3_adapter_reports_terminal_observations() -> None:
    env = SB3VecEnv(2, max_episode_steps=20, gait_ranges=SHORT)
    env.seed(1)
    obs = env.reset()
    assert obs.shape == (2, 104)
    rng = np.random.default_rng(0)
    seen = 0
    for _ in range(25):
        obs, _, done, infos = env.step(rng.uniform(-0.3, 0.3, (2, 21)))
        for i in np.flatnonzero(done):
            seen += 1
            assert infos[i]["terminal_observation"].shape == (104,)
            assert isinstance(infos[i]["TimeLimit.truncated"], bool)
    assert seen >= 2


def test_scripted_policy_on_observations_tracks_the_zmp_better_than_the_zero_action() -> None:
    from agents.scripted import ScriptedPolicy

    env = gym.make("Rh1Walk-v0")
    policy = ScriptedPolicy(env)
    totals = {}
    for name in ("zero", "scripted"):
        ret = zmp = 0.0
        for seed in (3, 4):
            obs, _ = env.reset(seed=seed)
            policy.reset()
            while True:
                a = np.zeros(env.action_space.shape) if name == "zero" else policy(obs)
                assert a.shape == env.action_space.shape and np.all(np.abs(a) <= 1.0)
                obs, r, term, trunc, info = env.step(a)
                ret += r
                zmp += info["reward_zmp"]
                assert not term
                if trunc:
                    break
        totals[name] = (ret, zmp)
    assert totals["scripted"][1] > totals["zero"][1]
    assert totals["scripted"][0] > totals["zero"][0]
    with pytest.raises(ValueError, match="action_mode='residual'"):
        ScriptedPolicy(gym.make("Rh1Walk-v0", action_mode="torque"))


def test_pushes_are_seeded_and_validated() -> None:
    def run(seed):
        env = gym.make("Rh1Walk-v0", push_impulse=(6.0, 9.0), push_interval=(0.5, 0.8))
        obs, _ = env.reset(seed=seed)
        out = []
        for _ in range(60):
            obs, _, term, trunc, info = env.step(np.zeros(env.action_space.shape))
            out.append(obs)
            if term or trunc:
                break
        return np.array(out), info["pushes"]

    a, na = run(5)
    b, nb = run(5)
    np.testing.assert_array_equal(a, b)
    assert na == nb >= 1
    quiet = gym.make("Rh1Walk-v0")
    obs, _ = quiet.reset(seed=5)
    for _ in range(len(a)):
        obs, _, _, _, info = quiet.step(np.zeros(quiet.action_space.shape))
    assert info["pushes"] == 0 and not np.allclose(obs, a[-1])
    with pytest.raises(EnvConfigError, match="push_impulse"):
        gym.make("Rh1Walk-v0", push_impulse=(5.0, 1.0))
    with pytest.raises(EnvConfigError, match="push_duration"):
        gym.make("Rh1Walk-v0", push_duration=0.0)
