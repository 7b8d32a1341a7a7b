"""Rh1Walk-v1: the Rh-1 humanoid walking velocity commands on ZMP-preview references made online.

## Description

The robot, physics, actions and PD of ``Rh1Walk-v0``, with two differences. Each robot follows a
velocity command (vx, vy, ωz) in its heading frame, redrawn every U(4, 10) s (10 % of draws are
zero: stand still), or set by hand. And its reference is made online while it walks
(``rh1_env.gait.online``): footsteps planned from the command (each committed when the foot before it lands), the ZMP
reference, Kajita's preview control with the gains of the batch generator, swing feet, joint
references by closed-form leg IK, and the contact-consistent feed-forward, 40 ms ahead of the robot.
Episodes last 1000 steps (20 s) and end early only by a fall or a diverging simulation. Nothing is
generated or cached at reset.

## Action space

``Box(-1, 1, (21,), float32)`` as in v0: by default residual PD targets around the online reference
θ_ref(t + 20 ms) + ``residual_scale``·a (``action_mode`` residual, absolute, pose or torque; pose: the
standing pose + ``residual_scale``·a, for policies that learn without the reference in their action).
With ``step_action`` > 0, ``Box(-1, 1, (23,))``: the last two numbers a_s move the next step by
``step_action``·a_s metres, ahead of and to the left of the pelvis heading (the generator's step offset: taken
at the step's commit and again at its lift-off, within the step limits; closing steps and swinging feet do not
move), so that a policy can change its steps, not only its joints; with ``step_action_deadband`` d, a_s of norm
≤ d moves nothing and a larger one a_s (|a_s| − d) / ((1 − d) |a_s|). ``action_rate`` counts the joints only.

## Observation space

``Box(-inf, inf, (105,), float32)``; ``env.unwrapped.observation_structure`` maps names to slices.

| index | name | meaning |
|---|---|---|
| 0–20 | joint_pos | joint angles θ (rad) |
| 21–41 | joint_vel | joint rates θ̇ (rad/s) |
| 42–44 | gravity | gravity direction in the pelvis frame |
| 45–47 | base_lin_vel | pelvis linear velocity, pelvis frame (m/s) |
| 48–50 | base_ang_vel | pelvis angular velocity, pelvis frame (rad/s) |
| 51 | base_height | pelvis height above the floor (m) |
| 52–54 | com | COG relative to the stance sole (x, y in its heading frame; z height) |
| 55–56 | zmp | measured ZMP relative to the stance sole (0 when airborne) |
| 57–58 | foot_force | vertical floor force on the left, right foot / m g |
| 59–60 | phase | sin, cos of the stride phase (0 while standing) |
| 61–66 | next_steps | next two footsteps (x, y, yaw in (−π, π]) relative to the stance sole, from the command |
| 67–69 | command | (vx, vy, ωz) commanded, heading frame |
| 70–71 | ref_com | reference COG (x, y) now, stance frame |
| 72–73 | ref_com_vel | reference COG velocity now, stance axes |
| 74–81 | ref_zmp_ahead | reference ZMP now and at +0.1, +0.2, +0.4 s as planned now, stance frame |
| 82–83 | ref_zmp_motion | the ZMP the reference motion itself makes (multibody, its inverse dynamics), stance frame |
| 84–104 | ref_joint_pos | reference joint angles now |

The stance sole is the reference's support foot (in double support the next one; standing with no step planned, the
left; waiting through the start delay, the first single support's).

## Rewards

v0's eight terms (``Rh1Walk-v0``'s table), tracking the online reference, plus

| term | weight | value |
|---|---|---|
| velocity | 1.0 | exp(−‖v − v_cmd‖² / 0.25²), v the COG velocity over the step in the pelvis heading frame |
| yaw_rate | 0.5 | exp(−(ω_z − ω_cmd)² / 0.3²), ω_z the pelvis angular velocity about the world z axis |
| velocity_mean | 0 | exp(−‖v̄ − v̄_cmd‖² / 0.1²), means over the last ``reward_window`` (default one stride: 1.7 s) |
| yaw_rate_mean | 0 | exp(−(ω̄_z − ω̄_cmd)² / 0.2²), the same window |
| action_rate | 0 | −mean over the joints of (a_t − a_{t−1})² (the clipped actions) |
| joint_limits | 0 | −Σ of the joint angles beyond the URDF limits (rad) |
| foot_slip | 0 | −Σ horizontal speed (m/s) over the step of each sole carrying more than 10 % of m g |
| contact_force | 0 | −Σ over the soles of max(f_z / m g − 1.5, 0), f_z the vertical floor force (impacts) |
| heading | 0 | exp(−wrap(ψ − ψ_ref)² / 0.4²), ψ the pelvis yaw, ψ_ref the reference pelvis's at the same sample |
| action_bound | 0 | −mean over the action components of max(abs(a) − 1, 0)², a as given, before the clip to ±1 |

action_bound needs the unclipped actions: rsl_rl and RLlib pass them, SB3's PPO clips to the action space first
(there the term is 0). The last eight are off by default; ``configs/rsl_rl/scratch_smooth.yaml`` turns the first
five of them on, ``configs/rsl_rl/scratch_gentle.yaml`` the first six. The stride means
reward what ``agents.eval_v1`` measures (the window's mean velocity) rather than the foot-to-foot sway
within a stride; the regularisers are legged_gym's and humanoid-gym's against a stamping gait.

Each weighted term is in ``info["reward_<term>"]``; ``info["command"]`` and ``info["velocity"]``
hold the command and the measured (vx, vy, ωz), ``info["zmp_ref"]``, ``info["com_ref"]`` the reference now.

## Starting state

Standing at the origin facing +x: the generator's first sample (knees bent, COG 0.66 m above
mid-feet) plus uniform noise of ± ``reset_noise_scale`` on the joint angles and rates, lowered onto
the floor. A command given while standing starts the walk ``start_delay`` (0.7 s) later: the preview
controller needs to see the first weight shift coming (at 0.4 s the COG starts so abruptly that the
scripted controller falls in 12 % of episodes).

## Episode end

*terminated*: as v0 (pelvis below 0.45 m, tilt over 0.8 rad, a non-foot link on the floor, or
divergence), and, with ``max_com_error`` > 0 (default 0, off; a training device, DeepMimic's early
termination on tracking), when the COG strays that far (m, horizontally) from the reference's; that is
not a fall (``info["fallen"]`` stays false). *truncated*: the registered ``max_episode_steps`` (1000 = 20 s).

## Commands

``commands`` in ``configs/env.yaml``: ranges ``vx`` [−0.1, 0.3] m/s, ``vy`` [−0.1, 0.1] m/s, ``wz``
[−0.4, 0.4] rad/s, ``zero_probability`` 0.1, ``interval`` [4, 10] s. Ranges beyond what the legs reach
raise ``EnvConfigError``; combinations beyond reach (0.3 m/s while turning at 0.4 rad/s moves the
outer foot more than ``gait.max_step_length``) are drawn again. Set by hand with
``env.unwrapped.set_command([vx, vy, wz])`` (held until the next reset) or
``reset(options={"command": [vx, vy, wz]})`` (held for the episode); the native vector env's
``set_command(command, robots=None)`` and the SB3 adapter's ``set_command(command, indices)`` set them
per robot. A NaN, a wrong shape or a command beyond reach raises ``ValueError`` naming it.

## Arguments

``gymnasium.make("Rh1Walk-v1", config=None, **kwargs)``: every argument of v0 (``configs/env.yaml``),
plus ``command_ranges``, ``command_zero_probability``, ``command_interval``, ``start_delay`` and
``reference_init`` (an episode starts U(range) s into its reference walk, at the reference's pose and
velocity: reference state initialisation; default [0, 0], standing) and ``capture_point_gain``,
``capture_point_deadband``, ``capture_point_max`` (capture-point stepping: each step, at its commit and
again at its lift-off, moves by gain × (|Δξ| − deadband) along Δξ, the measured capture point
c + ċ/ω less the reference's; default gain 0, off), ``step_action`` (m; > 0: the action has 23 numbers, the
last two the policy's own offset of the next step, ahead and to the left of its pelvis heading, × step_action,
moved as capture-point stepping moves it and added to it; default 0, off), ``step_action_deadband`` (the step
action's radial deadband, default 0) and ``reward_window`` (s, the window
of the stride-mean rewards; default None: one stride of the gait, so it follows ``gait_timing``); the
``gait`` ranges of v0 are not used. ``render_mode="rerun"`` logs every step
(the command and the measured velocity in ``plots/velocity``).

## Version history

* v1: velocity commands, online references, 20 s episodes, observation with the command (105 numbers),
  velocity and yaw-rate rewards. Before any release (0.1.0) its footsteps moved from being committed
  at lift-off to the landing before (references differ after a command change); ``action_mode`` pose
  ``reference_init``, ``capture_point``, ``step_action`` and
  ``step_action_deadband`` were added with defaults that change nothing; so were the
  reward terms velocity_mean, yaw_rate_mean, action_rate, joint_limits, foot_slip, contact_force, heading and
  action_bound (weight 0),
  ``reward_window`` and ``max_com_error`` (0). ``reward_window``'s default went from 1.7 s to one stride
  of the gait, the same 1.7 s at the default timing.
* v0: one precomputed 8-step gait per episode (``rh1_env.walk_env``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from .command_core import OBS_SIZE_V1, CommandCore, observation_structure_v1
from .core import EnvConfig
from .vector_env import Rh1WalkVectorEnv
from .walk_env import check_action

MAX_EPISODE_STEPS_V1 = 1000  # 20 s at 50 Hz


class Rh1WalkV1Env(gym.Env):
    """Rh1Walk-v1 (see the module docstring for the tables)."""

    metadata: ClassVar[dict] = {"render_modes": ["rerun"], "render_fps": 50}

    def __init__(
        self,
        config: str | Path | dict | None = None,
        render_mode: str | None = None,
        rerun_path: str | Path = "runs/rerun/episode_{episode:03d}.rrd",
        **kwargs: Any,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.render_mode = render_mode
        self._recording = None
        if render_mode == "rerun":
            from .recorder import EnvRecording

            self._recording = EnvRecording(rerun_path)
        self.config = EnvConfig.from_yaml_and_kwargs(config, **kwargs)
        self.core = CommandCore(1, self.config, parallel=False)
        self.core.footsteps_in_info = render_mode == "rerun"  # RerunRecorderWrapper sets it too
        self.action_space = spaces.Box(-1.0, 1.0, (self.core.n_action,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (OBS_SIZE_V1,), dtype=np.float32)
        self.observation_structure = observation_structure_v1()
        self.metadata = {**self.metadata, "render_fps": round(self.config.control_frequency)}

    @property
    def dt(self) -> float:
        return self.core.control_dt

    @property
    def reference(self) -> None:
        """v1 has no precomputed reference (the recorder reads the online one from ``info``)."""
        return None

    @property
    def command(self) -> NDArray:
        """The command in force, (vx, vy, ωz)."""
        return self.core.command[0].copy()

    def set_command(self, command: Any, hold: bool = True) -> None:
        """Command (vx, vy, ωz) from now on (heading frame); with ``hold`` not redrawn until the next reset."""
        self.core.set_command(np.asarray(command, dtype=float), [0], hold=hold)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        command = None if options is None else options.get("command")
        self.core.reset_robot(0, self.np_random, command)
        obs, _, _, _, info = self.core.evaluate(single=True)
        info = {k: info[k] for k in ("command", "velocity", "zmp_ref", "com_ref", "footsteps") if k in info}
        info["time"] = 0.0
        if self._recording is not None:
            self._recording.start(self, info)
        return obs[0].astype(np.float32), info

    def step(self, action):
        a = check_action(action, self.action_space.shape)
        diverged = self.core.apply(a[None])
        obs, reward, terminated, truncated, info = self.core.evaluate(diverged, single=True)
        if self._recording is not None:
            self._recording.step(self, float(reward[0]), info)
        return obs[0].astype(np.float32), float(reward[0]), bool(terminated[0]), bool(truncated[0]), info

    def render(self) -> None:
        """With ``render_mode="rerun"`` every step is already logged (one ``.rrd`` per episode); returns None."""
        return None

    def close(self) -> None:
        if self._recording is not None:
            self._recording.flush()
        super().close()


class Rh1WalkV1VectorEnv(Rh1WalkVectorEnv):
    """N Rh1Walk-v1 robots in one :class:`dynamics.BatchSimulator` and one online generator.

    Gymnasium 1.x vector API as ``Rh1WalkVectorEnv`` (autoreset NextStep or SameStep; sub-env i of
    ``reset(seed=s)`` seeded with s + i). ``reset(options={"command": ...})`` takes one command for
    every robot or one per robot; :meth:`set_command` sets them any time.
    """

    core_class = CommandCore
    obs_size = OBS_SIZE_V1
    structure = staticmethod(observation_structure_v1)
    reset_option = "command"

    def __init__(
        self,
        num_envs: int = 1,
        config: str | Path | dict | None = None,
        max_episode_steps: int | None = MAX_EPISODE_STEPS_V1,
        **kwargs: Any,
    ) -> None:
        super().__init__(num_envs, config, max_episode_steps=max_episode_steps, **kwargs)

    def set_command(self, command: Any, robots: Any = None, hold: bool = True) -> None:
        """(vx, vy, ωz) for every robot, or (len(robots), 3) / (3,) for ``robots``; validated."""
        self.core.set_command(np.asarray(command, dtype=float), robots, hold=hold)

    @property
    def command(self) -> NDArray:
        return self.core.command.copy()


__all__ = ["MAX_EPISODE_STEPS_V1", "Rh1WalkV1Env", "Rh1WalkV1VectorEnv"]
