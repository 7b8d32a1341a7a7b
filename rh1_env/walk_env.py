"""Rh1Walk-v0: learned walking on the Rh-1 humanoid, rewarded for tracking ZMP-preview gaits.

## Description

The Rh-1 humanoid (1.35 m, 50 kg, 21 joints) on a spring-damper floor, simulated with the
screw-theory multibody dynamics of ``dynamics``. Each episode draws a reference gait (footsteps,
ZMP reference, preview-control COG, whole-body IK: ``rh1_env.gait``) and rewards the robot for
walking it. The default action is a residual on the reference's joint targets: the zero action
plays the reference with joint PD and the reference's inverse-dynamics feed-forward.

## Action space

``Box(-1, 1, (21,), float32)``, joints in ``model.joint_names`` order; out-of-range values are
clipped. ``action_mode``:

| mode | meaning of a_j |
|---|---|
| ``residual`` (default) | PD target θ_ref,j(t + 20 ms) + ``residual_scale``·a_j (rad) |
| ``absolute`` | PD target at the middle of the joint's range + half the range · a_j |
| ``pose`` | PD target at the nominal standing pose + ``residual_scale``·a_j (rad) |
| ``torque`` | joint torque effort_limit_j · a_j (no PD, no feed-forward) |

Control runs at ``control_frequency`` (50 Hz); each step runs the physics substeps (1 ms) in
compiled calls, the reference targets advancing every 5 ms inside the step.

## Observation space

``Box(-inf, inf, (104,), float32)``; ``env.unwrapped.observation_structure`` maps names to slices.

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
| 59–60 | phase | sin, cos of the stride phase |
| 61–66 | next_steps | next two footsteps (x, y, yaw) relative to the stance sole (yaw wrapped to (−π, π]) |
| 67–74 | ref_com_ahead | reference COG (x, y) now and at +0.1, +0.2, +0.4 s, stance frame |
| 75–82 | ref_zmp_ahead | reference ZMP (x, y) now and at +0.1, +0.2, +0.4 s, stance frame |
| 83–103 | ref_joint_pos | reference joint angles now |

The stance sole is the reference's support foot (in double support, the next one).

## Rewards

reward = Σ weight_term · term, each weight a constructor argument (``reward_weights``) and a
field of ``configs/env.yaml``; each weighted term is in ``info["reward_<term>"]``.

| term | weight | value |
|---|---|---|
| zmp | 1.0 | exp(−‖p − p_ref‖² / 0.05²), p the measured ZMP (e⁻⁴ = 0.018 when airborne) |
| com | 1.0 | exp(−‖c − c_ref‖² / 0.05²) |
| joints | 0.5 | exp(−‖θ − θ_ref‖² / 0.5²) |
| feet | 0.5 | exp(−Σ‖sole − sole_ref‖² / 0.05²) (horizontal) |
| progress | 1.0 | horizontal COG step along the reference's / the reference's ([−1, 1.5]; 0 if it moves < 10 µm) |
| alive | 1.0 | 1 per step until termination |
| torque | 0.1 | −mean((τ / τ_max)²) |
| energy | 0.01 | −Σ |τ θ̇| dt (J per step) |

## Starting state

The first sample of the drawn reference gait (standing, knees bent) plus uniform noise of
± ``reset_noise_scale`` on the joint angles and rates, lowered to rest on the floor.
``reset(options={"gait": GaitParams | dict})`` chooses the gait instead of drawing it from the
``gait`` ranges of the YAML (step count, length, width, turn; drawn on a grid). Generating a gait
takes ≈ 0.3 s; prepared gaits are cached in memory and on disk (``~/.cache/rh1_walk``, keyed by
the parameters, the code and the robot), and ``env.unwrapped.core.sampler.prefill()`` prepares
the whole grid ahead of training.

## Episode end

*terminated*: the pelvis below ``min_pelvis_height`` (0.45 m), the pelvis tilted more than
``max_tilt`` (0.8 rad), a link other than the feet on the floor, or a diverging simulation
(``info["diverged"]``). *truncated*: the reference gait is over (its standstill at the end has
been held), or the registered ``max_episode_steps`` (1500) is reached.

## Arguments

``gymnasium.make("Rh1Walk-v0", config=None, **kwargs)``: ``config`` a YAML path or dict in the
shape of ``configs/env.yaml`` (the default), every field of which can also be given as a keyword
(``action_mode``, ``control_frequency``, ``residual_scale``, ``feedforward``, ``kp_leg``,
``kd_leg``, ``kp_upper``, ``kd_upper``, ``reset_noise_scale``, ``gait_ranges``, ``gait_grid``,
``gait_cache_size``, ``gait_cache_dir``, ``reward_weights``, ``reward_scales``, ``min_pelvis_height``, ``max_tilt``,
``terminate_on_non_foot_contact``, ``push_impulse``, ``push_interval``, ``push_duration``, ``sim_config``).
A wrong field raises ``EnvConfigError`` naming it. With ``push_impulse`` above zero the pelvis is
pushed horizontally in a random direction every ``push_interval`` seconds (``info["pushes"]``
counts them), drawn from the reset's seed.
``render_mode="rerun"`` logs every step to Rerun (``rh1_env.recorder``: robot, COG, ZMP, support
polygon, footprints, reaction forces, reward terms), one ``.rrd`` per episode at ``rerun_path``
(default ``runs/rerun/episode_{episode:03d}.rrd``); ``RerunRecorderWrapper`` does the same as a wrapper.

## Version history

* v0: first version (before release the observation gained the reference COG and ZMP *now*: 104 numbers).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .core import OBS_SIZE, EnvConfig, WalkCore, observation_structure


def check_action(action: Any, shape: tuple[int, ...]) -> np.ndarray:
    """The action as float64, or a ValueError naming the expected shape / the bad values."""
    a = np.asarray(action, dtype=np.float64)
    if a.shape != shape:
        raise ValueError(f"action must have shape {shape}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError("action contains NaN or inf")
    return a


class Rh1WalkEnv(gym.Env):
    """Rh1Walk-v0 (see the module docstring for the tables)."""

    metadata: ClassVar[dict] = {"render_modes": ["rerun"], "render_fps": 50}

    def __init__(self, config: str | Path | dict | None = None, render_mode: str | None = None,
                 rerun_path: str | Path = "runs/rerun/episode_{episode:03d}.rrd", **kwargs: Any) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.render_mode = render_mode
        self._recording = None
        if render_mode == "rerun":
            from .recorder import EnvRecording

            self._recording = EnvRecording(rerun_path)
        self.config = EnvConfig.from_yaml_and_kwargs(config, **kwargs)
        self.core = WalkCore(1, self.config, parallel=False)
        nj = self.core.nj
        self.action_space = spaces.Box(-1.0, 1.0, (nj,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (OBS_SIZE,), dtype=np.float32)
        self.observation_structure = observation_structure()
        self.metadata = {**self.metadata, "render_fps": round(self.config.control_frequency)}

    @property
    def dt(self) -> float:
        return self.core.control_dt

    @property
    def reference(self):
        """The current episode's ``ReferenceGait``."""
        return self.core.gaits[0].ref

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        gait = None if options is None else options.get("gait")
        self.core.reset_robot(0, self.np_random, gait)
        obs = self.core.evaluate()[0]
        if self._recording is not None:
            self._recording.start(self)
        return obs[0].astype(np.float32), self._info_reset()

    def _info_reset(self) -> dict:
        g = self.core.gaits[0].ref.params
        return {"gait": g, "time": 0.0}

    def step(self, action):
        a = check_action(action, self.action_space.shape)
        diverged = self.core.apply(a[None])
        obs, reward, terminated, truncated, info = self.core.evaluate(diverged)
        info = {k: (v[0] if np.ndim(v) >= 1 else v) for k, v in info.items()}
        if self._recording is not None:
            self._recording.step(self, float(reward[0]), info)
        return obs[0].astype(np.float32), float(reward[0]), bool(terminated[0]), bool(truncated[0]), info

    def render(self) -> None:
        """With ``render_mode="rerun"`` every step is already logged (one ``.rrd`` per episode, written at
        the next reset and at ``close``: ``rerun_path``, ``{episode}`` the episode index); returns None."""
        return None

    def close(self) -> None:
        if self._recording is not None:
            self._recording.flush()
        super().close()
