"""Rh1Walk-v1: registration, spaces, commands (set, drawn, validated), determinism, the native vector
env against single envs, and walking the online reference."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import rh1_env  # noqa: F401
from rh1_env.command_core import OBS_LAYOUT_V1, OBS_SIZE_V1
from rh1_env.command_env import Rh1WalkV1VectorEnv
from rh1_env.core import EnvConfig, EnvConfigError


def test_registered_spaces_and_observation_table() -> None:
    env = gym.make("Rh1Walk-v1")
    assert env.spec.max_episode_steps == 1000
    assert env.observation_space.shape == (OBS_SIZE_V1,) == (105,)
    s = env.unwrapped.observation_structure
    assert sum(sl.stop - sl.start for sl in s.values()) == OBS_SIZE_V1 and list(s) == [n for n, _, _ in OBS_LAYOUT_V1]
    obs, info = env.reset(seed=0, options={"command": [0.19, 0.0, 0.1]})
    np.testing.assert_allclose(obs[s["command"]], [0.19, 0.0, 0.1], atol=1e-6)
    np.testing.assert_allclose(obs[s["gravity"]], [0, 0, -1], atol=1e-3)
    obs, r, _, _, info = env.step(np.zeros(21))
    for key in ("command", "velocity", "zmp_ref", "com_ref", "reward_velocity", "reward_yaw_rate"):
        assert key in info
    assert abs(r - sum(v for k, v in info.items() if k.startswith("reward_"))) < 1e-9


def test_zero_action_walks_the_commanded_speed() -> None:
    env = gym.make("Rh1Walk-v1")
    env.reset(seed=1, options={"command": [0.19, 0.0, 0.0]})
    for _ in range(400):  # 8 s
        _, _, term, _, info = env.step(np.zeros(21))
        assert not term
    x0 = info["x_position"]
    for _ in range(170):  # two steps
        _, _, term, _, info = env.step(np.zeros(21))
    assert abs((info["x_position"] - x0) / 3.4 - 0.19) < 0.02


def test_same_seed_same_episode_and_vector_env_equals_single_envs() -> None:
    def single(seed: int) -> np.ndarray:
        env = gym.make("Rh1Walk-v1")
        obs = [env.reset(seed=seed)[0]]
        for _ in range(30):
            obs.append(env.step(np.zeros(21))[0])
        return np.array(obs)

    a, b = single(5), single(5)
    np.testing.assert_array_equal(a, b)
    venv = Rh1WalkV1VectorEnv(2)
    obs = [venv.reset(seed=5)[0]]
    for _ in range(30):
        obs.append(venv.step(np.zeros((2, 21)))[0])
    obs = np.array(obs)
    np.testing.assert_array_equal(obs[:, 0], a)
    np.testing.assert_array_equal(obs[:, 1], single(6))


def test_commands_by_hand_per_robot_and_drawn() -> None:
    venv = Rh1WalkV1VectorEnv(3)
    venv.reset(seed=0)
    venv.set_command([0.1, 0.0, 0.0], robots=[1])
    np.testing.assert_array_equal(venv.command[1], [0.1, 0.0, 0.0])
    assert venv.core.hold[1] and not venv.core.hold[0]
    # drawn commands lie in the configured ranges and are redrawn
    core = venv.core
    rng = np.random.default_rng(0)
    draws = np.array([core.draw_command(rng) for _ in range(500)])
    assert np.all(draws[:, 0] >= -0.1) and np.all(draws[:, 0] <= 0.3) and np.all(np.abs(draws[:, 2]) <= 0.4)
    assert 0.05 < np.mean(np.all(draws == 0, axis=1)) < 0.15
    from rh1_env.vector_env import SB3VecEnv

    sb3 = SB3VecEnv(2, version="v1")
    sb3.reset()
    sb3.env_method("set_command", [0.0, 0.05, 0.0], indices=[0])
    np.testing.assert_array_equal(sb3.venv.command[0], [0.0, 0.05, 0.0])


@pytest.mark.parametrize(
    ("command", "match"),
    [([np.nan, 0, 0], "NaN"), ([1, 2], "shape"), ([0.6, 0, 0], "vx = 0.6 m/s is out of range")],
)
def test_bad_commands_raise(command, match) -> None:
    env = gym.make("Rh1Walk-v1")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        env.unwrapped.set_command(command)
    with pytest.raises(ValueError, match=match):
        env.reset(options={"command": command})


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"command_ranges": {"vx": [-0.1, 0.6]}}, "commands.vx"),
        ({"command_ranges": {"vz": [0, 1]}}, "commands.vz"),
        ({"command_interval": [0.0, 1.0]}, "commands.interval"),
        ({"command_zero_probability": 2.0}, "commands.zero_probability"),
        ({"capture_point_gain": -1.0}, "capture_point.gain"),
        ({"capture_point_deadband": float("nan")}, "capture_point.deadband"),
        ({"step_action": -0.1}, "step_action"),
        ({"step_action": float("nan")}, "step_action"),
        ({"step_action": 0.5}, "step_action"),
        ({"step_action_deadband": -0.1}, "step_action_deadband"),
        ({"step_action_deadband": 1.0}, "step_action_deadband"),
        ({"step_action_deadband": float("nan")}, "step_action_deadband"),
        ({"step_action_deadband": 0.2}, "step_action_deadband"),  # without a step action
    ],
)
def test_bad_command_config_names_the_field(kwargs, match) -> None:
    with pytest.raises(EnvConfigError, match=match):
        gym.make("Rh1Walk-v1", **kwargs)


def test_bad_yaml_commands_section(tmp_path) -> None:
    import yaml

    from rh1_env.core import ENV_YAML

    cfg = yaml.safe_load(ENV_YAML.read_text())
    cfg["commands"]["speed"] = 1.0
    path = tmp_path / "env.yaml"
    path.write_text(yaml.safe_dump(cfg))
    with pytest.raises(EnvConfigError, match=r"commands\.speed"):
        gym.make("Rh1Walk-v1", config=str(path))
    cfg["commands"].pop("speed")
    cfg["capture_point"]["lag"] = 1.0
    path.write_text(yaml.safe_dump(cfg))
    with pytest.raises(EnvConfigError, match=r"capture_point\.lag"):
        gym.make("Rh1Walk-v1", config=str(path))


def test_reference_state_initialisation_starts_on_the_reference_walk() -> None:
    """reference_init: the episode starts t0 ~ U(range) s into the reference walk, at its pose and velocity:
    with no reset noise the joints are the reference's and the COG then moves with the reference COG
    velocity (the generator's cart state, an independent record from the joints' finite differences)."""
    env = gym.make("Rh1Walk-v1", reference_init=(2.0, 4.0), reset_noise_scale=0.0)
    env.reset(seed=3, options={"command": [0.2, 0.0, 0.0]})
    core = env.unwrapped.core
    k0 = int(core.k0[0])
    assert 400 <= k0 <= 800
    q_ref = core.gen.sample("q", k0, [0])[0]
    np.testing.assert_allclose(core.sim.q[0, 7:], q_ref[7:], atol=1e-12)
    c0 = core.sim.com()[0].copy()
    v_ref = core.gen.sample("com_vel", k0, [0])[0]
    env.step(np.zeros(21))
    v = (core.sim.com()[0, :2] - c0[:2]) / core.control_dt
    assert np.linalg.norm(v - v_ref) < 0.06, (v, v_ref)
    assert np.linalg.norm(v_ref) > 0.1  # mid-walk, not standing
    with pytest.raises(EnvConfigError, match="reference_init"):
        gym.make("Rh1Walk-v1", reference_init=(3.0, 1.0))
    with pytest.raises(EnvConfigError, match="reference_init"):
        gym.make("Rh1Walk-v0", reference_init=(0.0, 1.0))


def test_pose_action_mode_targets_the_standing_pose() -> None:
    """action_mode pose: PD targets = the nominal standing pose + residual_scale·a, nothing of the reference:
    a zero action holds the robot near that pose while the reference walks away."""
    from rh1_env.gait.ik import crouched_configuration

    env = gym.make("Rh1Walk-v1", action_mode="pose", feedforward=False, reset_noise_scale=0.0)
    env.reset(seed=0, options={"command": [0.2, 0.0, 0.0]})
    core = env.unwrapped.core
    pose = crouched_configuration(core.model)[7:]
    for _ in range(100):  # 2 s
        _, _, term, _, info = env.step(np.zeros(21))
        assert not term
    assert np.abs(core.sim.q[0, 7:] - pose).max() < 0.05
    assert abs(info["x_position"]) < 0.05  # it did not follow the walking reference
    a = np.zeros(21)
    j = core.model.joint_id("l_shoulder_pitch")
    a[j] = 0.4
    for _ in range(50):
        env.step(a)
    assert abs(core.sim.q[0, 7 + j] - (pose[j] + 0.25 * 0.4)) < 0.02


def test_step_action_moves_the_next_step_by_its_offset_along_the_pelvis_heading() -> None:
    """step_action: two more action numbers, the next step's offset (ahead, left) in the pelvis-heading frame.
    Two robots on the same seed and command, turning; robot 1 asks for a step 5 cm ahead from 3 s on. The
    first step target that differs differs by exactly 5 cm (the planner is translation-invariant), in the
    direction of robot 1's pelvis heading (the oracle: the yaw of its measured quaternion, by scipy)."""
    from scipy.spatial.transform import Rotation

    venv = Rh1WalkV1VectorEnv(2, step_action=0.05)
    assert venv.single_action_space.shape == (23,)
    venv.reset(seed=[4, 4], options={"command": [0.1, 0.0, 0.4]})
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros((2, 21)))
    a = np.zeros((2, 23))
    headings = []
    for t in range(300):
        if t == 150:
            a[1, 21] = 1.0
        _, _, term, trunc, info = venv.step(a)
        assert not (term.any() or trunc.any())
        q = venv.core.sim.q[1]
        headings.append(Rotation.from_quat(q[3:7]).as_euler("ZYX")[0])
        d = info["footsteps"][1, 2, :2] - info["footsteps"][0, 2, :2]
        if np.abs(d).max() > 1e-9:
            break
    else:
        raise AssertionError("no step moved")
    assert t > 150
    np.testing.assert_allclose(np.linalg.norm(d), 0.05, atol=1e-9)
    turned = headings[150 - 1]
    assert abs(turned) > 0.5  # the robot has turned, so the frame matters
    assert abs(np.arctan2(d[1], d[0]) - headings[-1]) < 0.1
    with pytest.raises(EnvConfigError, match="step_action"):
        gym.make("Rh1Walk-v0", step_action=0.05)
    with pytest.raises(EnvConfigError, match="step_action"):
        gym.make("Rh1Walk-v0", step_action_deadband=0.2)


def test_step_action_deadband_leaves_small_actions_out_and_rescales_the_rest() -> None:
    """step_action_deadband d: a step action of norm ≤ d moves nothing; a larger one moves by
    step_action × (|a| − d) / (1 − d) along a. Three robots on one seed and command; from 3 s on robot 1 asks for
    0.45 (d = 0.5), robot 2 for 0.75 straight ahead: robot 1's steps are robot 0's (zero action) to the bit, robot
    2's first moved step lands 0.05 × 0.25 / 0.5 = 0.025 m from robot 0's (the closed form)."""
    venv = Rh1WalkV1VectorEnv(3, step_action=0.05, step_action_deadband=0.5)
    venv.reset(seed=[4, 4, 4], options={"command": [0.1, 0.0, 0.0]})
    a = np.zeros((3, 23))
    for t in range(300):
        if t == 150:
            a[1, 21], a[2, 21] = 0.45, 0.75
        _, _, term, _, info = venv.step(a)
        assert not term.any()
        steps = info["footsteps"]
        np.testing.assert_array_equal(steps[1], steps[0])
        d = steps[2, 2, :2] - steps[0, 2, :2]
        if np.abs(d).max() > 1e-9:
            break
    else:
        raise AssertionError("no step moved")
    np.testing.assert_allclose(np.linalg.norm(d), 0.025, atol=1e-9)


@pytest.mark.parametrize("deadband", [0.0, 0.3])
def test_capture_point_step_action_asks_for_what_capture_point_stepping_does(deadband) -> None:
    """The step action that ``capture_point_step_action(g)`` gives (the scripted teacher's) moves the steps as the
    env's own capture-point stepping with gain g does: the same seed, pushes of 15 N·s, the same footsteps, with
    and without a step-action deadband. The oracle is the capture_point section's path, which does not go through
    the action, its deadband or the pelvis frame."""
    kw = {"push_impulse": (15.0, 15.0), "push_interval": (1.0, 2.0)}
    a_env = Rh1WalkV1VectorEnv(1, capture_point_gain=1.0, **kw)
    b_env = Rh1WalkV1VectorEnv(1, step_action=0.15, step_action_deadband=deadband, **kw)
    for env in (a_env, b_env):
        env.reset(seed=7, options={"command": [0.15, 0.0, 0.1]})
    moved = 0
    for _ in range(200):
        step = b_env.core.capture_point_step_action(1.0)
        assert np.abs(step).max() <= 1.0
        moved += int(np.abs(step).max() > 0)
        _, _, term_a, _, info_a = a_env.step(np.zeros((1, 21)))
        _, _, term_b, _, info_b = b_env.step(np.concatenate([np.zeros((1, 21)), step], axis=1))
        assert term_a[0] == term_b[0]
        if term_a[0]:
            break
        np.testing.assert_allclose(info_b["footsteps"], info_a["footsteps"], atol=1e-9)
    assert moved > 10  # the pushes moved steps
    with pytest.raises(EnvConfigError, match="step_action"):
        a_env.core.capture_point_step_action(1.0)


def test_gait_timing_sets_the_reference_rhythm() -> None:
    """gait.timing overrides configs/gait.yaml's t_single / t_double for v1: on a constant command the
    reference foot is in the air t_single and lifts off every 2 (t_single + t_double) (closed form), the
    default timing gives 0.7 s and 1.7 s, and the velocity measure's window is that stride."""
    from rh1_env.gait.online import RING

    for timing, air, stride in (({}, 0.7, 1.7), ({"t_single": 0.4, "t_double": 0.1, "min_t_single": 0.4}, 0.4, 1.0)):
        env = Rh1WalkV1VectorEnv(1, gait_timing=timing)
        env.reset(seed=0, options={"command": [0.15, 0.0, 0.0]})
        core, c = env.core, []
        for _ in range(400):
            env.step(np.zeros((1, env.action_space.shape[1])))
            c.append(core.gen.rings["contact"][0, core.sample_index()[0] % RING, 0])
        c = np.array(c)
        lift = np.flatnonzero((c[1:] < 0.5) & (c[:-1] >= 0.5)) + 1
        land = np.flatnonzero((c[1:] >= 0.5) & (c[:-1] < 0.5)) + 1
        assert len(lift) >= 3
        np.testing.assert_allclose(np.diff(lift) * core.control_dt, stride, atol=1e-9)
        np.testing.assert_allclose((land[-2:] - lift[-2:]) * core.control_dt, air, atol=1e-9)
        assert core.window() == pytest.approx(stride) and core.window(2.0) == 2.0


def test_gait_timing_bad_values_are_named() -> None:
    for timing, field in (
        ({"t_singel": 0.4}, "t_singel"),
        ({"t_single": "fast"}, "t_single"),
        ({"t_double": float("nan")}, "t_double"),
        ({"t_single": -0.4}, "t_single"),
        ({"t_single": 0.4}, "min_t_single"),  # below configs/gait.yaml's min_t_single 0.5
        ({"t_single": 0.4013, "min_t_single": 0.4}, "t_single"),  # not a multiple of gait.dt
    ):
        with pytest.raises(ValueError, match=field):
            Rh1WalkV1VectorEnv(1, gait_timing=timing)
    with pytest.raises(EnvConfigError, match=r"gait\.timing"):
        Rh1WalkV1VectorEnv(1, gait_timing=[0.4])
    with pytest.raises(EnvConfigError, match=r"gait\.timing"):
        gym.make("Rh1Walk-v0", gait_timing={"t_single": 0.6})
    assert EnvConfig.from_yaml_and_kwargs({"gait": {"timing": {"t_single": 0.6}}}).gait_timing == {"t_single": 0.6}
