"""Rh1Walk-v1's stride-mean and regularising reward terms against their definitions, recomputed here in
numpy from what the env reports (``info["velocity"]``, ``info["command"]``, the simulator's joint angles,
sole poses and foot forces): velocity_mean, yaw_rate_mean, action_rate, joint_limits, foot_slip, contact_force,
action_bound, heading (against scipy's rotations of the measured and the reference pelvis quaternions)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dynamics.simulator import MEAS_FEET
from rh1_env.command_env import Rh1WalkV1VectorEnv
from rh1_env.core import EnvConfig, EnvConfigError
from rh1_env.gait.online import RING

WEIGHTS = {"velocity_mean": 2.0, "yaw_rate_mean": 1.0, "action_rate": 0.5, "joint_limits": 2.0, "foot_slip": 0.3}
SCALES = {"velocity_mean": 0.1, "yaw_rate_mean": 0.2}
LEG_PITCH = ("hip_pitch", "knee_pitch", "ankle_pitch")


def _rollout(steps: int, window: float | None = 0.4, actions=None, **kwargs):
    """Two robots given a command, standing in pose mode under small random actions, the elbows driven
    0.5 rad into their stops; per step: info, the clipped actions, q, the measurements, the reward.
    ``window`` None leaves ``reward_window`` at its default."""
    env = Rh1WalkV1VectorEnv(
        2,
        parallel=False,
        reward_weights=kwargs.pop("reward_weights", WEIGHTS),
        reward_scales=SCALES,
        action_mode="pose",
        residual_scale=0.5,
        feedforward=False,
        **({} if window is None else {"reward_window": window}),
        **kwargs,
    )
    env.reset(seed=[3, 4], options={"command": [0.2, 0.05, 0.3]})
    rng = np.random.default_rng(0)
    out = []
    for k in range(steps):
        a = rng.uniform(-0.2, 0.2, (2, 21)) if actions is None else actions(k)
        a[:, [3, 7]] = 1.5  # elbows: target 0.5 rad beyond their upper limit (clipped to a = 1)
        _, r, term, _, info = env.step(a)
        assert not term.any()
        out.append((info, np.clip(a, -1, 1), env.core.sim.q[:, 7:].copy(), env.core.sim.measurements.copy(), r))
    return env, out


def _check_window_means(out, W: int, ts) -> None:
    v = np.array([o[0]["velocity"] for o in out])  # (T, N, 3)
    c = np.array([o[0]["command"] for o in out])
    for t in ts:
        lo = max(0, t + 1 - W)
        dv = v[lo : t + 1].mean(0) - c[lo : t + 1].mean(0)
        want_v = 2.0 * np.exp(-(dv[:, 0] ** 2 + dv[:, 1] ** 2) / 0.1**2)
        want_w = 1.0 * np.exp(-(dv[:, 2] ** 2) / 0.2**2)
        np.testing.assert_allclose(out[t][0]["reward_velocity_mean"], want_v, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(out[t][0]["reward_yaw_rate_mean"], want_w, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize(
    "timing, W",
    [
        ({}, 85),  # configs/gait.yaml: a stride of 2 (0.7 + 0.15) s = 1.7 s = 85 control steps of 20 ms
        ({"t_single": 0.4, "t_double": 0.15, "min_t_single": 0.4}, 55),  # 2 (0.4 + 0.15) s = 1.1 s
    ],
)
def test_stride_means_default_to_one_stride_of_the_gait_timing(timing, W) -> None:
    """Without ``reward_window`` the stride-mean terms average over one stride of the env's rhythm, the
    window the evaluation measures velocity on, at the default timing and at a quicker one."""
    _, out = _rollout(W + 12, window=None, gait_timing=timing)
    _check_window_means(out, W, (10, W - 1, W, W + 11))


def test_stride_means_are_the_window_means_of_velocity_and_command() -> None:
    env, out = _rollout(40, window=0.4)  # W = 20 control steps
    W = 20
    _check_window_means(out, W, (5, 19, 20, 33, 39))
    # a second evaluation of the same step (the SameStep autoreset does one) leaves the window as it was
    before = out[-1][0]["reward_velocity_mean"]
    _, _, _, _, info = env.core.evaluate()
    np.testing.assert_array_equal(info["reward_velocity_mean"], before)


def test_action_rate_joint_limits_and_foot_slip_against_numpy() -> None:
    env, out = _rollout(30)
    m = env.core.model
    mg = env.core.mg
    soles = MEAS_FEET + 3 * 2
    hit_limits = hit_slip = False
    for t in range(1, 30):
        info, a, q, meas, _ = out[t]
        a_prev, meas_prev = out[t - 1][1], out[t - 1][3]
        np.testing.assert_allclose(info["reward_action_rate"], -0.5 * np.mean((a - a_prev) ** 2, axis=1), rtol=1e-12)
        excess = np.maximum(q - m.q_upper, 0) + np.maximum(m.q_lower - q, 0)
        np.testing.assert_allclose(info["reward_joint_limits"], -2.0 * excess.sum(1), rtol=1e-12, atol=1e-15)
        slip = np.zeros(2)
        for f in range(2):
            loaded = meas[:, MEAS_FEET + 3 * f + 2] > 0.1 * mg
            d = meas[:, soles + 4 * f : soles + 4 * f + 2] - meas_prev[:, soles + 4 * f : soles + 4 * f + 2]
            slip += loaded * np.linalg.norm(d, axis=1) / env.core.control_dt
        np.testing.assert_allclose(info["reward_foot_slip"], -0.3 * slip, rtol=1e-9, atol=1e-15)
        hit_limits |= bool(excess.sum() > 0)
        hit_slip |= bool(slip.sum() > 1e-4)
    assert hit_limits and hit_slip  # the checks saw non-zero values


def test_contact_force_against_numpy() -> None:
    """Squat and extend the legs in 0.12 s blocks: the robot hops (and falls, and is reset), and the
    push-offs load each sole with more than 1.5 body weights; the term is −w Σ max(f_z / m g − 1.5, 0) over
    the soles, f_z measured."""
    env = Rh1WalkV1VectorEnv(
        2,
        parallel=False,
        reward_weights={"contact_force": 3.0},
        action_mode="pose",
        residual_scale=0.5,
        feedforward=False,
        max_episode_steps=None,
    )
    env.reset(seed=[3, 4], options={"command": [0.0, 0.0, 0.0]})
    legs = [j for j, n in enumerate(env.core.model.joint_names) if n.split("_", 1)[1] in LEG_PITCH]
    mg = env.core.mg
    hit = 0
    for k in range(30):
        a = np.zeros((2, 21))
        a[:, legs] = 1.0 if (k // 6) % 2 == 0 else -1.0
        _, _, term, _, info = env.step(a)
        if term.any():  # a fall: the autoreset replaced the measurements
            continue
        f = env.core.sim.measurements[:, [MEAS_FEET + 2, MEAS_FEET + 5]] / mg
        want = -3.0 * np.maximum(f - 1.5, 0.0).sum(1)
        np.testing.assert_allclose(info["reward_contact_force"], want, rtol=1e-12, atol=1e-15)
        hit += int((want < 0).sum())
    assert hit >= 2  # the landings were above the free load


def test_reward_is_the_sum_of_its_terms_and_new_terms_default_off() -> None:
    _, out = _rollout(10)
    for info, _, _, _, r in out:
        np.testing.assert_allclose(r, sum(v for k, v in info.items() if k.startswith("reward_")), rtol=1e-12)
    cfg = EnvConfig.from_yaml_and_kwargs()
    assert all(cfg.reward_weights[k] == 0.0 for k in (*WEIGHTS, "contact_force", "heading", "action_bound"))
    env = Rh1WalkV1VectorEnv(1, parallel=False)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.ones((1, 21)))
    assert all(info[f"reward_{k}"][0] == 0.0 for k in (*WEIGHTS, "contact_force", "heading", "action_bound"))


def test_action_bound_against_numpy() -> None:
    """−w mean_j max(|a_j| − 1, 0)² of the actions as given (the env clips them to ±1 for the PD): zero inside
    the bound, and it grows beyond it, where every other term sees the same clipped action."""
    w = 0.3
    rng = np.random.default_rng(1)
    raw = [rng.uniform(-3.0, 3.0, (2, 21)) for _ in range(12)]
    raw[0][:] = rng.uniform(-1.0, 1.0, (2, 21))  # inside the bound: zero
    _, out = _rollout(12, actions=lambda k: raw[k].copy(), reward_weights={**WEIGHTS, "action_bound": w})
    for k, (info, _, _, _, r) in enumerate(out):
        a = raw[k].copy()
        a[:, [3, 7]] = 1.5  # as _rollout sets the elbows
        want = -w * (np.maximum(np.abs(a) - 1.0, 0.0) ** 2).mean(axis=1)
        np.testing.assert_allclose(info["reward_action_bound"], want, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(r, sum(v for n, v in info.items() if n.startswith("reward_")), rtol=1e-12)
    assert out[5][0]["reward_action_bound"].max() < -0.05
    np.testing.assert_allclose(out[0][0]["reward_action_bound"], -w * 2 * 0.25 / 21, rtol=1e-12)


def _heading(quat_xyzw: np.ndarray) -> np.ndarray:
    """The yaw of the pelvis's x axis in the floor plane, from scipy's rotation matrices."""
    R = Rotation.from_quat(quat_xyzw).as_matrix()
    return np.arctan2(R[:, 1, 0], R[:, 0, 0])


def _want_heading(env, weight: float, sigma: float) -> np.ndarray:
    core = env.core
    ref = core.gen.rings["q"][np.arange(core.num_envs), core.sample_index() % RING]
    d = np.angle(np.exp(1j * (_heading(core.sim.q[:, 3:7]) - _heading(ref[:, 3:7]))))  # wrapped to (−π, π]
    return weight * np.exp(-(d**2) / sigma**2), d


def test_heading_against_scipy_and_wraps_at_pi() -> None:
    """A robot standing still (pose mode, zero action) while its reference turns at 0.4 rad/s: the heading
    term follows exp(−wrap(ψ − ψ_ref)² / σ²) as the two part; then a robot turned to +3.0 rad against a
    reference at −3.0 rad is 0.28 rad off (not 6.0: the term wraps)."""
    env = Rh1WalkV1VectorEnv(
        2,
        parallel=False,
        reward_weights={"heading": 1.5},
        reward_scales={"heading": 0.3},
        action_mode="pose",
        residual_scale=0.5,
        feedforward=False,
    )
    env.reset(seed=[3, 4], options={"command": [0.0, 0.0, 0.4]})
    worst = 0.0
    for _ in range(100):
        _, _, term, _, info = env.step(np.zeros((2, 21)))
        assert not term.any()
        want, d = _want_heading(env, 1.5, 0.3)
        np.testing.assert_allclose(info["reward_heading"], want, rtol=1e-9, atol=1e-12)
        worst = max(worst, float(np.abs(d).max()))
    assert worst > 0.2  # the reference turned away from the standing robot
    # robot 0 turned to ψ = 3.0 rad, its reference now at −3.0 rad
    core = env.core
    q = core.sim.q[0].copy()
    q[3:7] = Rotation.from_euler("z", 3.0).as_quat()
    core.sim.reset_robot_on_floor(0, q)
    k = core.sample_index()[0] % RING
    core.gen.rings["q"][0, k, 3:7] = Rotation.from_euler("z", -3.0).as_quat()
    _, _, _, _, info = core.evaluate()
    want, d = _want_heading(env, 1.5, 0.3)
    assert abs(d[0]) == pytest.approx(2.0 * np.pi - 6.0, abs=1e-6)
    np.testing.assert_allclose(info["reward_heading"], want, rtol=1e-9, atol=1e-12)
    assert info["reward_heading"][0] > 0.5


@pytest.mark.parametrize("bad", [0.0, -1.0, "x"])
def test_bad_reward_window_names_the_field(bad) -> None:
    with pytest.raises(EnvConfigError, match="reward_window"):
        EnvConfig.from_yaml_and_kwargs(reward_window=bad)


def test_early_termination_on_com_error_matches_the_distance_to_the_reference() -> None:
    """``max_com_error``: terminated exactly when the horizontal COG distance to the reference's exceeds it."""
    for bound in (0.002, 0.05):
        env = Rh1WalkV1VectorEnv(2, parallel=False, max_com_error=bound, max_episode_steps=None)
        env.reset(seed=[7, 8], options={"command": [0.2, 0.0, 0.0]})
        seen = False
        for _ in range(60):
            _, _, term, _, info = env.step(np.zeros((2, 21)))
            d = np.linalg.norm(env.core.sim.com()[:, :2] - info["com_ref"][:, :2], axis=1)
            np.testing.assert_array_equal(term, (d > bound) | info["fallen"])
            assert not info["fallen"].any()
            seen |= bool(term.any())
            if term.any():
                break
        assert seen == (bound < 0.01)  # the zero action stays within 5 cm for 1.2 s, not within 2 mm
