"""The batched core of Rh1Walk-v1: N robots walking velocity commands on online ZMP references.

:class:`CommandCore` is to ``Rh1Walk-v1`` what :class:`rh1_env.core.WalkCore` is to v0: the single
env and the native vector env are thin shells over it, so a vector env of N robots gives the
numbers of N single envs with the same seeds. The physics is :class:`dynamics.BatchSimulator` (or MuJoCo,
``backend="mujoco"``, behind the same interface: :mod:`rh1_env.physics`); the
references come from :class:`rh1_env.gait.online.OnlineGait`, made ``LEAD`` samples (40 ms) ahead
of the robots, so nothing is generated at reset and nothing is cached.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ._kernels_v1 import observe_reward_v1_kernel
from .core import COMMAND_AXES, REWARD_TERMS_V1, SCALED_TERMS, EnvConfig, EnvConfigError, WalkCore, leg_mask
from .gait import GaitParams
from .gait.online import RING, OnlineGait, _base_rates
from .physics import make_simulator

_ACTION_BOUND = REWARD_TERMS_V1.index("action_bound")  # the column of the one term set outside the kernel

Array = NDArray[np.float64]
LEAD = 8  # samples the reference is made ahead of the robots (40 ms)

OBS_LAYOUT_V1: tuple[tuple[str, int, str], ...] = (
    ("joint_pos", 21, "joint angles θ (rad), model.joint_names order"),
    ("joint_vel", 21, "joint rates θ̇ (rad/s)"),
    ("gravity", 3, "gravity direction in the pelvis frame (unit vector)"),
    ("base_lin_vel", 3, "pelvis linear velocity, pelvis frame (m/s)"),
    ("base_ang_vel", 3, "pelvis angular velocity, pelvis frame (rad/s)"),
    ("base_height", 1, "pelvis height above the floor (m)"),
    ("com", 3, "COG: x, y relative to the stance sole in its frame; z above the floor (m)"),
    ("zmp", 2, "measured ZMP relative to the stance sole, stance-sole frame (m; 0 off the floor)"),
    ("foot_force", 2, "vertical floor force on the left and right foot / m g"),
    ("phase", 2, "gait stride phase φ: sin 2πφ, cos 2πφ (0 while standing)"),
    ("next_steps", 6, "next two footsteps (x, y, yaw, wrapped) relative to the stance sole (planned from the command)"),
    ("command", 3, "velocity command (vx, vy m/s; ωz rad/s), heading frame"),
    ("ref_com", 2, "reference COG (x, y) now, stance-sole frame"),
    ("ref_com_vel", 2, "reference COG velocity (x, y) now, stance-sole axes (m/s)"),
    ("ref_zmp_ahead", 8, "reference ZMP (x, y) now and at +0.1, +0.2, +0.4 s (as planned now), stance-sole frame"),
    ("ref_zmp_motion", 2, "ZMP the reference motion itself makes (multibody, its inverse dynamics) now, stance frame"),
    ("ref_joint_pos", 21, "reference joint angles now (rad)"),
)
OBS_SIZE_V1 = sum(n for _, n, _ in OBS_LAYOUT_V1)


def _deadband(a: Array, d: float) -> Array:
    """Radial deadband of the step action (``step_action_deadband``): 0 where |a| ≤ d, else
    a (|a| − d) / ((1 − d) |a|)."""
    if d <= 0.0:
        return a
    size = np.linalg.norm(a, axis=1, keepdims=True)
    return a * (np.maximum(size - d, 0.0) / ((1.0 - d) * np.maximum(size, 1e-12)))


def _deadband_inverse(b: Array, d: float) -> Array:
    """The step action whose :func:`_deadband` is b: 0 for b = 0, else b (d + (1 − d) |b|) / |b|."""
    if d <= 0.0:
        return b
    size = np.linalg.norm(b, axis=1, keepdims=True)
    return np.where(size > 0.0, b * ((d + (1.0 - d) * size) / np.maximum(size, 1e-300)), 0.0)


def quaternion_yaw(quat_xyzw: Array) -> Array:
    """The ZYX Euler yaw (rad) of unit quaternions (x, y, z, w) along the last axis: the heading of a frame's x
    axis in the floor plane."""
    x, y, z, w = (quat_xyzw[..., j] for j in range(4))
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def wrap_angle(x: Array) -> Array:
    """Angles (rad) wrapped to (−π, π]: the argument of e^{i x}."""
    return np.angle(np.exp(1j * np.asarray(x)))


def action_size(njoints: int, step_action: float) -> int:
    """Rh1Walk-v1's action: one number per joint, then, with ``step_action`` > 0, the next step's offset (x, y)
    in the pelvis-heading frame (:meth:`CommandCore.apply`)."""
    return njoints + (2 if step_action > 0.0 else 0)


def observation_structure_v1() -> dict[str, slice]:
    out, k = {}, 0
    for name, n, _ in OBS_LAYOUT_V1:
        out[name] = slice(k, k + n)
        k += n
    return out


def timed_gait(timing: dict, gait: GaitParams | None = None) -> GaitParams:
    """The gait an env with ``gait_timing`` plays: ``gait`` (default ``configs/gait.yaml``'s) with the timing's
    fields (t_single, t_double, min_t_single) over its own; ``GaitParams`` checks the result, and a bad field is
    named in an ``EnvConfigError``."""
    p = GaitParams.from_yaml() if gait is None else gait
    if not timing:
        return p
    try:
        return p.replace(**timing)
    except ValueError as exc:
        raise EnvConfigError(f"gait.timing {timing}: {exc}") from exc


class CommandCore:
    """N robots, their online references and commands: reset, act, observe, reward, terminate."""

    def __init__(self, num_envs: int, config: EnvConfig, parallel: bool = True, gait: GaitParams | None = None) -> None:
        self.config = cfg = config
        self.num_envs = N = int(num_envs)
        self.sim = make_simulator(cfg.backend, N, config=cfg.sim_config, parallel=parallel)
        self.model = m = self.sim.model
        self.nj = m.njoints
        self.n_action = action_size(self.nj, cfg.step_action)
        if cfg.step_action_deadband > 0.0 and cfg.step_action <= 0.0:
            raise EnvConfigError("step_action_deadband: the env has no step action (step_action is 0)")
        leg = leg_mask(m)
        if cfg.action_mode == "torque":
            self.sim.set_pd_gains(0.0, 0.0)
        else:
            self.sim.set_pd_gains(np.where(leg, cfg.kp_leg, cfg.kp_upper), np.where(leg, cfg.kd_leg, cfg.kd_upper))
        self.params = p = timed_gait(cfg.gait_timing, gait)
        self.control_dt = 1.0 / cfg.control_frequency
        self.n_sub = max(1, round(self.control_dt / self.sim.dt))
        self.ref_dt = p.dt
        self.chunks = round(self.control_dt / self.ref_dt)
        if abs(self.chunks * self.ref_dt - self.control_dt) > 1e-9 or self.n_sub % self.chunks:
            raise EnvConfigError(
                f"control_frequency: one control period ({self.control_dt:g} s) must be a whole number of "
                f"reference samples ({self.ref_dt:g} s) and of physics steps per sample"
            )
        self.lead_k = round(0.02 / self.ref_dt)  # joint targets 20 ms ahead, as the scripted controller
        self.gen = OnlineGait(
            N, p, m, start_delay=cfg.start_delay, lead=max(LEAD, self.lead_k + self.chunks), ff_stride=self.chunks
        )
        self._check_command_ranges()
        self.steps = np.zeros(N, dtype=np.int64)  # control steps since each robot's reset
        self.prev_com = np.zeros((N, 3))
        self._mid = 0.5 * (m.q_lower + m.q_upper)
        self._half = 0.5 * (m.q_upper - m.q_lower)
        self._pose = self.gen._q_nom[7:].copy()  # the nominal standing pose (action_mode pose)
        self.k0 = np.zeros(N, dtype=np.int64)  # each robot's reference sample at its reset (reference_init)
        self.mg = m.total_mass * float(np.linalg.norm(m.gravity))
        self._weights = np.array([cfg.reward_weights[t] for t in REWARD_TERMS_V1])
        self._scales = np.array([cfg.reward_scales[t] for t in SCALED_TERMS])
        self._obs = np.zeros((N, OBS_SIZE_V1))
        self._terms = np.zeros((N, len(REWARD_TERMS_V1)))
        self._reward = np.zeros(N)
        self._terminated = np.zeros(N, dtype=bool)
        self._fallen = np.zeros(N, dtype=bool)
        self._tilt = np.zeros(N)
        self.velocity = np.zeros((N, 3))
        self._cmd_rng: list[np.random.Generator | None] = [None] * N
        self._next_cmd = np.full(N, np.inf)
        self.hold = np.zeros(N, dtype=bool)  # a command set by hand: no redraws until the next reset
        self._tick = 0  # control steps since construction
        self._soonest = -math.inf
        self._push_rng: list[np.random.Generator | None] = [None] * N
        self._next_push = np.full(N, np.inf)
        self.pushes = np.zeros(N, dtype=np.int64)
        self._rows = np.arange(N)
        self.footsteps_in_info = True
        self._cp_com = np.zeros((N, 2))  # the COG at the last control step (capture-point stepping)
        self._action = np.zeros((N, self.nj))  # the clipped action of this control step, and the one before
        self._prev_action = np.zeros((N, self.nj))
        self._excess = np.zeros(N)  # mean over the action components of max(|a| − 1, 0)², before the clip
        # the stride-mean window (control steps): reward_window s, by default one stride of this gait
        W = max(1, round(self.window(cfg.reward_window) / self.control_dt))
        self._ring = np.zeros((N, W, 6))  # its last W measured (vx, vy, ωz) and commands
        self._sums = np.zeros((N, 6))  # their running sums
        self._last_update = np.zeros(N, dtype=np.int64)  # the step at which a robot's window last moved
        self._prev_sole = np.zeros((N, 2, 2))  # sole (x, y) at the last control step (foot_slip)
        self._omega = math.sqrt(float(np.linalg.norm(m.gravity)) / p.com_height)

    # -- commands -----------------------------------------------------------------------------------------
    def _check_command_ranges(self) -> None:
        """Every command range must lie within what the legs reach (``OnlineGait.max_speed``)."""
        top = self.gen.max_speed
        for j, key in enumerate(COMMAND_AXES):
            lo, hi = self.config.command_ranges[key]
            if max(abs(lo), abs(hi)) > top[j] + 1e-12:
                unit = "rad/s" if key == "wz" else "m/s"
                raise EnvConfigError(
                    f"commands.{key} = [{lo:g}, {hi:g}] {unit} goes beyond what the legs reach, ±{top[j]:.4g} {unit} "
                    f"(gait.max_step_length, max_side_step, max_turn_per_step over the shortest step period)"
                )

    def draw_command(self, rng: np.random.Generator) -> Array:
        """A command from the configured ranges (zero with ``command_zero_probability``); combinations the
        legs cannot reach (the outer foot of a fast turn) are drawn again."""
        cfg = self.config
        if rng.uniform() < cfg.command_zero_probability:
            return np.zeros(3)
        for _ in range(1000):
            c = np.array([rng.uniform(*cfg.command_ranges[k]) for k in COMMAND_AXES])
            try:
                self.gen.check_reach(c)
                return c
            except ValueError:
                continue
        raise EnvConfigError("commands: no reachable command found in 1000 draws; narrow the ranges")

    def next_command(self, rng: np.random.Generator) -> tuple[Array, float]:
        """A robot's next (command, seconds it lasts), drawn from its command generator ``rng`` in that order: the
        one draw order of ``reset_robot`` and the redraws, which replays of an episode's commands use as well
        (``benchmarks/command_draws.py``)."""
        return self.draw_command(rng), float(rng.uniform(*self.config.command_interval))

    def set_command(self, command: Array, robots: NDArray | None = None, hold: bool = True) -> None:
        """Set (vx, vy, ωz) for every robot or for ``robots`` (validated); with ``hold`` it is kept until the
        next reset instead of being redrawn."""
        idx = self._rows if robots is None else np.atleast_1d(np.asarray(robots, dtype=np.int64))
        self.gen.set_command(command, idx)
        self.hold[idx] = hold
        self._update_soonest()

    @property
    def command(self) -> Array:
        return self.gen.command

    def _commands_due(self) -> None:
        if self._soonest > self._tick:  # nothing due anywhere (the common case: one comparison)
            return
        due = np.flatnonzero((self.elapsed() >= self._next_cmd - 1e-9) & ~self.hold)
        for i in due:
            c, lasts = self.next_command(self._cmd_rng[i])
            self.gen.set_command(c, [int(i)])
            self._next_cmd[i] += lasts
        self._update_soonest()

    def _update_soonest(self) -> None:
        """The global step at which the next redraw of any robot is due (a lower bound)."""
        left = np.where(self.hold, np.inf, self._next_cmd - self.elapsed())
        soonest = float(left.min())
        self._soonest = math.inf if soonest == math.inf else self._tick + math.floor(soonest / self.control_dt - 1e-6)

    # -- time -----------------------------------------------------------------------------------------------
    def elapsed(self) -> Array:
        return self.steps * self.control_dt

    def sample_index(self) -> NDArray:
        """(N,) each robot's reference sample now."""
        return self.k0 + self.steps * self.chunks

    # -- reset ------------------------------------------------------------------------------------------------
    def reset_robot(self, i: int, rng: np.random.Generator, command: Array | None = None) -> None:
        """Robot i standing at the origin (the generator's first sample plus reset noise), with a drawn
        command (redrawn every ``command_interval``) or ``command`` held for the episode."""
        cfg = self.config
        self._cmd_rng[i] = np.random.default_rng(rng.integers(2**63))
        self._push_rng[i] = np.random.default_rng(rng.integers(2**63))
        if command is None:
            c, self._next_cmd[i] = self.next_command(self._cmd_rng[i])
            self.hold[i] = False
        else:
            c = self.gen.validate_command(np.asarray(command, dtype=float), "options['command']")[0]
            self.hold[i] = True
            self._next_cmd[i] = np.inf
        self.gen.reset(i, command=c)
        m = self.model
        # reference state initialisation (DeepMimic): start t0 ~ U(reference_init) s into the reference walk,
        # at its pose and velocity (central differences of its samples, as the feed-forward's)
        k0 = 0
        lo, hi = cfg.reference_init
        if hi > 0.0:
            k0 = round(rng.uniform(lo, hi) / self.ref_dt)
            if k0 > 0:
                self.gen.fast_forward(i, k0)
        self.k0[i] = k0
        noise = cfg.reset_noise_scale
        q = self.gen.sample("q", k0, [i])[0].copy()
        v = np.zeros(m.nv)
        if k0 > 0:
            q0, q2 = self.gen.sample("q", k0 - 1, [i])[0], self.gen.sample("q", k0 + 1, [i])[0]
            _base_rates(q0, q, q2, 2.0 * self.ref_dt, v)
        q[7:] = np.clip(q[7:] + rng.uniform(-noise, noise, self.nj), m.q_lower, m.q_upper)
        v[6:] += rng.uniform(-noise, noise, self.nj)
        self.sim.reset_robot_on_floor(i, q, v)
        self.steps[i] = 0
        self._update_soonest()
        self.prev_com[i] = self.sim.com()[i]
        self._cp_com[i] = self.prev_com[i, :2]
        self._action[i] = 0.0
        self._excess[i] = 0.0
        self._prev_action[i] = 0.0
        self._ring[i] = 0.0
        self._sums[i] = 0.0
        self._last_update[i] = 0
        self._prev_sole[i] = self.sim.sole_poses()[i, :, :2]
        lo, hi = cfg.push_interval
        self._next_push[i] = self._push_rng[i].uniform(lo, hi) if cfg.push_impulse[1] > 0 else np.inf
        self.pushes[i] = 0

    # pushes as in v0: the same attributes (config, elapsed(), _next_push, _push_rng, sim, pushes)
    _push_due = WalkCore._push_due

    # -- stepping -------------------------------------------------------------------------------------------
    def apply(self, actions: Array) -> NDArray:
        """One control period for every robot in one compiled call; the references then move on by one
        period (one compiled call). Returns the divergence flags."""
        cfg = self.config
        self._commands_due()
        if cfg.push_impulse[1] > 0:
            self._push_due()
        act = np.clip(actions, -1.0, 1.0)
        self._excess[:] = ((actions - act) ** 2).mean(axis=1)  # the action_bound term's (evaluate)
        a = act[:, : self.nj]
        if cfg.capture_point_gain > 0.0 or cfg.step_action > 0.0:
            offset = self._capture_point_offsets() if cfg.capture_point_gain > 0.0 else np.zeros((self.num_envs, 2))
            if cfg.step_action > 0.0:
                offset += self._step_action_offsets(act[:, self.nj :])
            self.gen.set_step_offset(offset)
            self._cp_com[:] = self.sim.com()[:, :2]
        self._prev_action[:] = self._action
        self._action[:] = a
        k = self.sample_index()[None, :] + np.arange(self.chunks)[:, None]  # (chunks, N)
        slots = k % RING
        rows = self._rows[None, :]
        R = self.gen.rings
        if cfg.action_mode == "torque":
            tau = np.broadcast_to(self.model.effort_limit * a, (self.chunks, self.num_envs, self.nj))
            diverged = self.sim.step(np.ascontiguousarray(tau), self.n_sub, np.zeros_like(tau))
        else:
            tau = R["tau"][rows, slots] if cfg.feedforward else np.zeros((self.chunks, self.num_envs, self.nj))
            if cfg.action_mode == "residual":
                target = R["q"][rows, (k + self.lead_k) % RING, 7:] + cfg.residual_scale * a[None]
            elif cfg.action_mode == "pose":
                target = np.broadcast_to(self._pose + cfg.residual_scale * a, tau.shape).copy()
            else:
                target = np.broadcast_to(self._mid + self._half * a, tau.shape).copy()
            diverged = self.sim.step(np.ascontiguousarray(tau), self.n_sub, np.ascontiguousarray(target))
        self.steps += 1
        self._tick += 1
        self.gen.advance(self.chunks)
        return diverged

    def window(self, seconds: float | None = None) -> float:
        """The window (s) of the velocity measure: ``seconds``, or by default one stride of this env's gait,
        two steps of ``GaitParams.step_period`` (1.7 s at ``configs/gait.yaml``'s timing), so that the window
        holds whole strides and the sway from foot to foot averages out whatever the timing."""
        return 2.0 * self.params.step_period if seconds is None else float(seconds)

    def heading(self) -> tuple[Array, Array]:
        """cos ψ, sin ψ of each robot's pelvis heading ψ: the ZYX Euler yaw of its measured quaternion (x, y, z, w)
        (the heading the step action and capture-point stepping use)."""
        yaw = quaternion_yaw(self.sim.q[:, 3:7])
        return np.cos(yaw), np.sin(yaw)

    def _step_action_offsets(self, a: Array) -> Array:
        """The step action (``step_action``): the policy's own step offset, ``step_action`` × a metres along the
        pelvis heading (a[:, 0]) and to its left (a[:, 1]), in the world frame. The generator moves the next step
        by it at its commit and again at its lift-off, within the step limits (``OnlineGait.set_step_offset``).
        With ``step_action_deadband`` d, a step action of norm |a| ≤ d moves nothing and a larger one moves
        a (|a| − d) / ((1 − d) |a|): the small outputs a network gives on every step leave the steps alone."""
        c, s = self.heading()
        d = self.config.step_action * _deadband(a, self.config.step_action_deadband)
        return np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]], axis=1)

    def capture_point_error(self) -> Array:
        """Δξ, (N, 2) world frame: the measured capture point ξ = c + ċ/ω, ω = √(g/z_c) (the linear inverted
        pendulum's divergent component, Pratt 2006, Englsberger 2015; ċ over the last control period) less the
        reference's at the present sample. No side effects (the last period's COG moves on in :meth:`apply`)."""
        c = self.sim.com()[:, :2]
        cdot = (c - self._cp_com) / self.control_dt
        slot = self.sample_index() % RING
        R = self.gen.rings
        ref = R["com"][self._rows, slot, :2] + R["com_vel"][self._rows, slot] / self._omega
        return c + cdot / self._omega - ref

    def _capture_point_step(self, err: Array, gain: float) -> Array:
        """Capture-point stepping's offset: gain × (|Δξ| − deadband) along Δξ, at most ``capture_point.max``."""
        cfg = self.config
        size = np.linalg.norm(err, axis=1)
        excess = np.clip(gain * (size - cfg.capture_point_deadband), 0.0, cfg.capture_point_max)
        return err * (excess / np.maximum(size, 1e-12))[:, None]

    def capture_point_step_action(self, gain: float) -> Array:
        """The step action (``step_action``) that asks for capture-point stepping with ``gain`` now, (N, 2) in
        [-1, 1]: :meth:`_capture_point_step`'s offset in the pelvis-heading frame / ``step_action`` (the scripted
        teacher's step action, ``agents.teacher``)."""
        if self.config.step_action <= 0.0:
            raise EnvConfigError("step_action: the env has no step action (step_action is 0)")
        off = self._capture_point_step(self.capture_point_error(), gain)
        c, s = self.heading()
        local = np.stack([c * off[:, 0] + s * off[:, 1], -s * off[:, 0] + c * off[:, 1]], axis=1)
        return np.clip(_deadband_inverse(local / self.config.step_action, self.config.step_action_deadband), -1.0, 1.0)

    def _capture_point_offsets(self) -> Array:
        """Capture-point stepping (``OnlineGait`` module doc, item 1): the next step committed moves by
        gain × (|Δξ| − deadband) along Δξ (:meth:`capture_point_error`), at most ``capture_point.max``: the
        offset returned, (N, 2) world frame."""
        return self._capture_point_step(self.capture_point_error(), self.config.capture_point_gain)

    # -- observation and reward -----------------------------------------------------------------------------
    def evaluate(
        self, diverged: NDArray | None = None, single: bool = False
    ) -> tuple[Array, Array, NDArray, NDArray, dict]:
        """Observations, rewards, terminated, truncated (never: the time limit is the wrapper's) and info
        (``single``: robot 0's, as plain values). ``info["footsteps"]`` (the footholds and the next two
        steps, for the recorder) is included when ``footsteps_in_info`` is set (the vector env: always)."""
        N = self.num_envs
        diverged = np.zeros(N, dtype=bool) if diverged is None else diverged
        k = self.sample_index()
        slot = k % RING
        prev = np.maximum(k - self.chunks, 0) % RING
        R = self.gen.rings
        cfg = self.config
        observe_reward_v1_kernel(
            self.sim.states,
            self.sim.measurements,
            self.model.nq,
            2,
            slot,
            prev,
            R["q"],
            R["com"],
            R["com_vel"],
            R["zmp"],
            R["zmp_ahead"],
            R["feet"],
            R["stance"],
            R["steps"],
            R["stride"][self._rows, slot],
            R["mb_zmp"],
            self.gen.command,
            self.prev_com,
            self.sim.applied_torque,
            self.model.effort_limit,
            self.mg,
            self.sim.floor.height,
            self.control_dt,
            self._weights,
            self._scales,
            cfg.min_pelvis_height,
            cfg.max_tilt,
            self.sim.non_foot_contact(),
            cfg.terminate_on_non_foot_contact,
            diverged,
            self._action,
            self._prev_action,
            self.model.q_lower,
            self.model.q_upper,
            self.steps,
            self._last_update,
            self._ring,
            self._sums,
            self._prev_sole,
            self._obs,
            self._terms,
            self._reward,
            self._terminated,
            self._fallen,
            self._tilt,
            self.velocity,
        )
        # action bound: −w mean_j max(|a_j| − 1, 0)² of the actions as given, before the env's clip to ±1; a Gaussian
        # policy whose mean sits beyond the bound gets no gradient from the other terms (they see the clipped
        # action), this one pulls it back (docs/sim2sim.md)
        j = _ACTION_BOUND
        self._terms[:, j] = -self._weights[j] * self._excess
        self._reward += self._terms[:, j]
        if cfg.max_com_error > 0.0:  # early termination on tracking (DeepMimic): the COG strayed from the reference
            d = self.sim.com()[:, :2] - R["com"][self._rows, slot, :2]
            self._terminated |= (d[:, 0] ** 2 + d[:, 1] ** 2) > cfg.max_com_error**2
        q = self.sim.q
        rows = self._rows
        if single:  # one robot's info as plain numbers and vectors (the single env), without batch copies
            info = {f"reward_{t}": float(self._terms[0, j]) for j, t in enumerate(REWARD_TERMS_V1)}
            s0 = int(slot[0])
            info.update(
                command=self.gen.command[0].copy(),
                velocity=self.velocity[0].copy(),
                zmp_ref=R["zmp"][0, s0].copy(),
                com_ref=R["com"][0, s0].copy(),
                tilt=float(self._tilt[0]),
                fallen=bool(self._fallen[0]),
                diverged=bool(diverged[0]),
                time=float(self.steps[0] * self.control_dt),
                x_position=float(q[0, 0]),
                y_position=float(q[0, 1]),
                pushes=int(self.pushes[0]),
            )
            if self.footsteps_in_info:
                info["footsteps"] = self._footsteps(slot)[0]
        else:
            info = {f"reward_{t}": self._terms[:, j].copy() for j, t in enumerate(REWARD_TERMS_V1)}
            info.update(
                {
                    "command": self.gen.command.copy(),
                    "velocity": self.velocity.copy(),
                    "zmp_ref": R["zmp"][rows, slot],
                    "com_ref": R["com"][rows, slot],
                    "tilt": self._tilt.copy(),
                    "fallen": self._fallen.copy(),
                    "diverged": diverged.copy(),
                    "time": self.elapsed(),
                    "x_position": q[:, 0].copy(),
                    "y_position": q[:, 1].copy(),
                    "pushes": self.pushes.copy(),
                }
            )
            if self.footsteps_in_info:
                info["footsteps"] = self._footsteps(slot)
        truncated = np.zeros(N, dtype=bool)
        return self._obs.copy(), self._reward.copy(), self._terminated.copy(), truncated, info

    def _footsteps(self, slot: NDArray) -> Array:
        """(N, 4, 4) rows (x, y, yaw, side): the two footholds now (side 0 left, 1 right; a swinging foot at
        its committed target) and the next two footsteps to be placed (side 2)."""
        R = self.gen.rings
        out = np.zeros((self.num_envs, 4, 4))
        feet = R["feet"][self._rows, slot]
        out[:, :2, :2] = feet[:, :, :2]
        out[:, :2, 2] = feet[:, :, 3]
        out[:, 0, 3], out[:, 1, 3] = 0.0, 1.0
        steps = R["steps"][self._rows, slot]
        swing = R["contact"][self._rows, slot] < 0.5  # (N, 2): a swinging foot is shown at its target
        for f in range(2):
            out[swing[:, f], f, :3] = steps[swing[:, f], 0]
        out[:, 2:, :3] = steps
        out[:, 2:, 3] = 2.0
        return out


__all__ = [
    "LEAD",
    "OBS_LAYOUT_V1",
    "OBS_SIZE_V1",
    "CommandCore",
    "action_size",
    "observation_structure_v1",
    "timed_gait",
]
