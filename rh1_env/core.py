"""The batched core shared by ``Rh1WalkEnv`` (N = 1) and the native vector env (N robots).

Both environments are thin shells over :class:`WalkCore`, so a vector env of N robots gives
the numbers of N single envs with the same seeds (its sub-env i is seeded with seed + i, as
Gymnasium's ``SyncVectorEnv`` does). The physics is :class:`dynamics.BatchSimulator`; the
references are :class:`rh1_env.gait.ReferenceGait`; nothing here re-implements either.
"""

from __future__ import annotations

import hashlib
import math
import os
import pickle
from collections import OrderedDict
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

import dynamics as dyn

from ._kernels import observe_reward_kernel
from .gait import GaitParams
from .gait.feedforward import contact_consistent_feedforward
from .gait.ik import crouched_configuration
from .gait.reference import ReferenceGait, generate_reference
from .physics import BACKENDS, make_simulator

Array = NDArray[np.float64]
CONFIG_DIR = Path(__file__).resolve().parents[1] / "configs"
ENV_YAML = CONFIG_DIR / "env.yaml"

ACTION_MODES = ("residual", "absolute", "pose", "torque")
REWARD_TERMS = ("zmp", "com", "joints", "feet", "progress", "alive", "torque", "energy")
# Rh1Walk-v1 adds the velocity-tracking terms, per step and over the stride (moving averages), and the
# regularisers of a learned gait: action rate, joint angles beyond their limits, sliding loaded soles, impacts;
# the pelvis heading against the reference's; and the actions beyond the bound ±1, before the env clips them
REWARD_TERMS_V1 = (
    *REWARD_TERMS,
    "velocity",
    "yaw_rate",
    "velocity_mean",
    "yaw_rate_mean",
    "action_rate",
    "joint_limits",
    "foot_slip",
    "contact_force",
    "heading",
    "action_bound",
)
COMMAND_AXES = ("vx", "vy", "wz")
GAIT_TIMING = ("t_single", "t_double", "min_t_single")  # v1 gait.timing fields (GaitParams)
# the exp-kernel terms, with a σ each
SCALED_TERMS = (
    "zmp",
    "com",
    "joints",
    "feet",
    "velocity",
    "yaw_rate",
    "velocity_mean",
    "yaw_rate_mean",
    "heading",
)
LOOKAHEAD = (0.0, 0.1, 0.2, 0.4)  # s: reference COG and ZMP now and ahead in the observation


def leg_mask(model: dyn.Model) -> NDArray[np.bool_]:
    """Which joints belong to the legs (hip, knee, ankle): they get the leg PD gains."""
    return np.array(["hip" in n or "knee" in n or "ankle" in n for n in model.joint_names])


class EnvConfigError(ValueError):
    """A bad environment argument or YAML field; the message names it."""


def _num(value: Any, name: str, lo: float | None = None, hi: float | None = None, strict: bool = False) -> float:
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            raise EnvConfigError(f"{name} must be a number, got {value!r}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise EnvConfigError(f"{name} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise EnvConfigError(f"{name} must be finite, got {value!r}")
    if lo is not None and (value < lo or (strict and value == lo)):
        raise EnvConfigError(f"{name} must be {'>' if strict else '≥'} {lo}, got {value!r}")
    if hi is not None and value > hi:
        raise EnvConfigError(f"{name} must be ≤ {hi}, got {value!r}")
    return value


def _range(value: Any, name: str, integer: bool = False) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise EnvConfigError(f"{name} must be a [low, high] pair, got {value!r}")
    lo, hi = (_num(v, name) for v in value)
    if hi < lo:
        raise EnvConfigError(f"{name}: high {hi} < low {lo}")
    if integer and (lo != round(lo) or hi != round(hi)):
        raise EnvConfigError(f"{name} must be integers, got {value!r}")
    return lo, hi


@dataclass(frozen=True)
class EnvConfig:
    """Every argument of the environment (``configs/env.yaml`` documents each)."""

    control_frequency: float = 50.0
    action_mode: str = "residual"
    residual_scale: float = 0.25
    feedforward: bool = True
    kp_leg: float = 2000.0
    kd_leg: float = 40.0
    kp_upper: float = 300.0
    kd_upper: float = 6.0
    reset_noise_scale: float = 0.01
    gait_ranges: dict = field(
        default_factory=lambda: {
            "n_steps": (6, 10),
            "step_length": (0.06, 0.16),
            "step_width": (0.17, 0.20),
            "turn_per_step": (-0.15, 0.15),
        }
    )
    gait_grid: dict = field(default_factory=lambda: {"step_length": 0.02, "step_width": 0.01, "turn_per_step": 0.05})
    gait_cache_size: int = 256
    gait_cache_dir: Any = None  # None: default_cache_dir(); a path; False or "": no disk cache
    reward_weights: dict = field(
        default_factory=lambda: {
            "zmp": 1.0,
            "com": 1.0,
            "joints": 0.5,
            "feet": 0.5,
            "progress": 1.0,
            "alive": 1.0,
            "torque": 0.1,
            "energy": 0.01,
            "velocity": 1.0,
            "yaw_rate": 0.5,
            "velocity_mean": 0.0,
            "yaw_rate_mean": 0.0,
            "action_rate": 0.0,
            "joint_limits": 0.0,
            "foot_slip": 0.0,
            "contact_force": 0.0,
            "heading": 0.0,
            "action_bound": 0.0,
        }
    )
    reward_scales: dict = field(
        default_factory=lambda: {
            "zmp": 0.05,
            "com": 0.05,
            "joints": 0.5,
            "feet": 0.05,
            "velocity": 0.25,
            "yaw_rate": 0.3,
            "velocity_mean": 0.1,
            "yaw_rate_mean": 0.2,
            "heading": 0.4,
        }
    )
    # s, the window of velocity_mean and yaw_rate_mean; None: one stride of the env's gait (two step periods,
    # CommandCore.window: 1.7 s at configs/gait.yaml's timing, 1.1 s at gait_timing {t_single: 0.4, t_double: 0.15})
    reward_window: float | None = None
    # Rh1Walk-v1: velocity commands (heading frame) drawn from these ranges, redrawn every command_interval s
    command_ranges: dict = field(default_factory=lambda: {"vx": (-0.1, 0.3), "vy": (-0.1, 0.1), "wz": (-0.4, 0.4)})
    command_zero_probability: float = 0.1
    command_interval: tuple = (4.0, 10.0)
    start_delay: float = 0.7  # s from a command given while standing to the first weight shift
    reference_init: tuple = (0.0, 0.0)  # v1: s into the reference walk at which an episode starts, drawn
    capture_point_gain: float = 0.0  # v1: next step moved by gain × the capture-point error beyond the deadband
    capture_point_deadband: float = 0.03  # m
    capture_point_max: float = 0.15  # m, the largest step offset
    step_action: float = 0.0  # v1: m of step offset at a step action of ±1 (two more action numbers); 0: off
    step_action_deadband: float = 0.0  # v1: step actions of norm up to this move nothing (the rest rescaled)
    gait_timing: dict = field(default_factory=dict)  # v1: t_single / t_double / min_t_single (s) over configs/gait.yaml
    min_pelvis_height: float = 0.45
    max_com_error: float = 0.0  # v1: end the episode when the COG strays this far (m) from the reference's; 0: off
    max_tilt: float = 0.8
    terminate_on_non_foot_contact: bool = True
    push_impulse: tuple = (0.0, 0.0)  # N·s, horizontal pushes on the pelvis; (0, 0): none
    push_interval: tuple = (2.0, 4.0)  # s between pushes (the first after one draw too)
    push_duration: float = 0.1  # s over which a push's force acts
    sim_config: Any = None  # a path or dict for dynamics.SimConfig (None: configs/sim.yaml)
    backend: str = "ours"  # the physics: ours (dynamics.BatchSimulator) | mujoco (rh1_env.mujoco_sim)

    @classmethod
    def from_yaml_and_kwargs(cls, config: str | Path | dict | None = None, **kwargs: Any) -> EnvConfig:
        """``configs/env.yaml`` (or ``config``), then keyword arguments on top; all validated."""
        if isinstance(config, dict):
            data = dict(config)
        else:
            path = ENV_YAML if config is None else Path(config)
            data = dict(dyn.contact.load_yaml(path))
        flat: dict[str, Any] = {}
        for key, val in data.items():
            if key == "gait":
                if not isinstance(val, dict):
                    raise EnvConfigError("gait must be a mapping")
                val = dict(val)
                if "grid" in val:
                    flat["gait_grid"] = val.pop("grid")
                if "cache_size" in val:
                    flat["gait_cache_size"] = val.pop("cache_size")
                if "cache_dir" in val:
                    flat["gait_cache_dir"] = val.pop("cache_dir")
                if "timing" in val:
                    flat["gait_timing"] = val.pop("timing")
                flat["gait_ranges"] = val
            elif key == "reward":
                flat["reward_weights"] = val
            elif key == "commands":
                if not isinstance(val, dict):
                    raise EnvConfigError("commands must be a mapping")
                for k2, v2 in val.items():
                    if k2 in COMMAND_AXES:
                        flat.setdefault("command_ranges", {})[k2] = v2
                    elif k2 in ("zero_probability", "interval", "start_delay"):
                        flat["start_delay" if k2 == "start_delay" else f"command_{k2}"] = v2
                    else:
                        raise EnvConfigError(
                            f"commands.{k2}: unknown field; fields: vx, vy, wz, zero_probability, interval, start_delay"
                        )
            elif key == "disturbances":
                if not isinstance(val, dict):
                    raise EnvConfigError("disturbances must be a mapping")
                for k2, v2 in val.items():
                    flat[k2 if k2.startswith("push_") else f"push_{k2}"] = v2
            elif key == "capture_point":
                if not isinstance(val, dict):
                    raise EnvConfigError("capture_point must be a mapping")
                for k2, v2 in val.items():
                    if k2 not in ("gain", "deadband", "max"):
                        raise EnvConfigError(f"capture_point.{k2}: unknown field; fields: gain, deadband, max")
                    flat[f"capture_point_{k2}"] = v2
            elif key == "termination":
                if not isinstance(val, dict):
                    raise EnvConfigError("termination must be a mapping")
                for k2, v2 in val.items():
                    flat["terminate_on_non_foot_contact" if k2 == "non_foot_contact" else k2] = v2
            else:
                flat[key] = val
        flat.update(kwargs)
        known = {f.name for f in fields(cls)}
        unknown = set(flat) - known
        if unknown:
            raise EnvConfigError(f"unknown argument(s) {sorted(unknown)}; known: {sorted(known)}")
        return cls()._validated(**flat)

    def _validated(self, **changes: Any) -> EnvConfig:
        c = replace(self, **changes)
        out: dict[str, Any] = {}
        out["control_frequency"] = _num(c.control_frequency, "control_frequency", 1.0, 1000.0)
        if c.backend not in BACKENDS:
            raise EnvConfigError(f"backend must be one of {BACKENDS}, got {c.backend!r}")
        if c.action_mode not in ACTION_MODES:
            raise EnvConfigError(f"action_mode must be one of {ACTION_MODES}, got {c.action_mode!r}")
        for name in (
            "residual_scale",
            "kp_leg",
            "kd_leg",
            "kp_upper",
            "kd_upper",
            "reset_noise_scale",
            "min_pelvis_height",
            "max_com_error",
            "max_tilt",
        ):
            out[name] = _num(getattr(c, name), name, 0.0)
        for name in ("feedforward", "terminate_on_non_foot_contact"):
            if not isinstance(getattr(c, name), bool):
                raise EnvConfigError(f"{name} must be true or false, got {getattr(c, name)!r}")
        ranges = {}
        if not isinstance(c.gait_ranges, dict):
            raise EnvConfigError("gait must be a mapping of [low, high] ranges")
        for key, val in c.gait_ranges.items():
            if key not in ("n_steps", "step_length", "step_width", "turn_per_step"):
                raise EnvConfigError(f"gait.{key}: unknown range (n_steps, step_length, step_width, turn_per_step)")
            ranges[key] = _range(val, f"gait.{key}", integer=key == "n_steps")
        out["gait_ranges"] = {**EnvConfig().gait_ranges, **ranges}
        if out["gait_ranges"]["n_steps"][0] < 1:
            raise EnvConfigError("gait.n_steps must be ≥ 1")
        if not isinstance(c.gait_grid, dict):
            raise EnvConfigError("gait.grid must be a mapping")
        grid = {}
        for key, val in c.gait_grid.items():
            if key not in ("step_length", "step_width", "turn_per_step"):
                raise EnvConfigError(f"gait.grid.{key}: unknown field")
            grid[key] = _num(val, f"gait.grid.{key}", 0.0)
        out["gait_grid"] = {**EnvConfig().gait_grid, **grid}
        out["push_impulse"] = _range(c.push_impulse, "disturbances.push_impulse")
        out["push_interval"] = _range(c.push_interval, "disturbances.push_interval")
        if out["push_impulse"][0] < 0 or out["push_interval"][0] <= 0:
            raise EnvConfigError("disturbances: push_impulse must be ≥ 0 and push_interval > 0")
        out["push_duration"] = _num(c.push_duration, "disturbances.push_duration", 0.0, 10.0, strict=True)
        out["gait_cache_size"] = int(_num(c.gait_cache_size, "gait.cache_size", 1.0))
        if not (c.gait_cache_dir is None or c.gait_cache_dir is False or isinstance(c.gait_cache_dir, (str, Path))):
            raise EnvConfigError(f"gait.cache_dir must be a path, null or false, got {c.gait_cache_dir!r}")
        if not isinstance(c.reward_weights, dict):
            raise EnvConfigError("reward must be a mapping of weights")
        for key in c.reward_weights:
            if key not in REWARD_TERMS_V1:
                raise EnvConfigError(f"reward.{key}: unknown term; terms: {', '.join(REWARD_TERMS_V1)}")
        out["reward_weights"] = {
            **EnvConfig().reward_weights,
            **{k: _num(v, f"reward.{k}") for k, v in c.reward_weights.items()},
        }
        if not isinstance(c.reward_scales, dict):
            raise EnvConfigError("reward_scales must be a mapping")
        for key in c.reward_scales:
            if key not in SCALED_TERMS:
                raise EnvConfigError(f"reward_scales.{key}: unknown term")
        out["reward_scales"] = {
            **EnvConfig().reward_scales,
            **{k: _num(v, f"reward_scales.{k}", 0.0, strict=True) for k, v in c.reward_scales.items()},
        }
        if not isinstance(c.command_ranges, dict):
            raise EnvConfigError("commands must be a mapping of [low, high] ranges (vx, vy, wz)")
        cr = {}
        for key, val in c.command_ranges.items():
            if key not in COMMAND_AXES:
                raise EnvConfigError(f"commands.{key}: unknown command; commands: vx, vy, wz")
            cr[key] = _range(val, f"commands.{key}")
        out["command_ranges"] = {**EnvConfig().command_ranges, **cr}
        out["command_zero_probability"] = _num(c.command_zero_probability, "commands.zero_probability", 0.0, 1.0)
        out["command_interval"] = _range(c.command_interval, "commands.interval")
        if out["command_interval"][0] <= 0.0:
            raise EnvConfigError(f"commands.interval must be > 0 s, got {list(out['command_interval'])}")
        out["start_delay"] = _num(c.start_delay, "commands.start_delay", 0.0, 10.0)
        out["capture_point_gain"] = _num(c.capture_point_gain, "capture_point.gain", 0.0, 2.0)
        out["capture_point_deadband"] = _num(c.capture_point_deadband, "capture_point.deadband", 0.0, 1.0)
        out["capture_point_max"] = _num(c.capture_point_max, "capture_point.max", 0.0, 1.0)
        out["step_action"] = _num(c.step_action, "step_action", 0.0, 0.3)
        out["step_action_deadband"] = _num(c.step_action_deadband, "step_action_deadband", 0.0, 0.9)
        if not isinstance(c.gait_timing, dict):
            raise EnvConfigError(f"gait.timing must be a mapping of {list(GAIT_TIMING)}, got {c.gait_timing!r}")
        for key in c.gait_timing:
            if key not in GAIT_TIMING:
                raise EnvConfigError(f"gait.timing.{key}: unknown field; fields: {', '.join(GAIT_TIMING)}")
        out["gait_timing"] = {k: _num(v, f"gait.timing.{k}", 0.0, 10.0, strict=True) for k, v in c.gait_timing.items()}
        if c.reward_window is not None:
            out["reward_window"] = _num(c.reward_window, "reward_window", 0.0, 100.0, strict=True)
        out["reference_init"] = _range(c.reference_init, "reference_init")
        if not 0.0 <= out["reference_init"][0] <= out["reference_init"][1] <= 20.0:
            raise EnvConfigError(f"reference_init must be a range within [0, 20] s, got {list(c.reference_init)}")
        return replace(c, **out)


@dataclass(frozen=True)
class PreparedGait:
    """A reference gait with what the environment reads from it at every step, precomputed."""

    ref: ReferenceGait
    tau_ff: Array  # (T, nj) contact-consistent inverse-dynamics torques
    stance: NDArray[np.int64]  # (T,) 0 = left, 1 = right: the support foot (double support: the next one)
    stride_phase: Array  # (T,) in [0, 1): position in the two-step stride
    next_steps: Array  # (T, 2, 3) the next two footsteps to be placed, world [x, y, yaw]
    ref_sole: Array  # (T, 2, 2) reference sole positions (x, y), left and right

    @classmethod
    def build(cls, ref: ReferenceGait, model: dyn.Model) -> PreparedGait:
        T = len(ref)
        phase = ref.phase
        stance = np.zeros(T, dtype=np.int64)
        nxt = 1 if ref.params.first_swing == "right" else 2  # the first single support's phase
        for k in range(T - 1, -1, -1):
            if phase[k] != 0:
                nxt = phase[k]
            stance[k] = 0 if nxt == 1 else 1
        p = ref.params
        t_walk = np.clip(ref.t - p.t_start - p.t_double, 0.0, None)
        stride = 2.0 * (p.t_single + p.t_double)
        steps = ref.plan.footsteps[2:]  # after the two initial feet
        lands = np.array([s.t_land for s in steps])
        poses = np.array([[s.x, s.y, s.yaw] for s in steps])
        nexti = np.searchsorted(lands, ref.t, side="right")
        idx = np.stack([np.minimum(nexti, len(steps) - 1), np.minimum(nexti + 1, len(steps) - 1)], 1)
        return cls(
            ref=ref,
            tau_ff=contact_consistent_feedforward(model, ref),
            stance=stance,
            stride_phase=(t_walk % stride) / stride,
            next_steps=poses[idx],
            ref_sole=np.stack([ref.left[:, :2], ref.right[:, :2]], 1),
        )


_SHARED_CACHE: OrderedDict[GaitParams, PreparedGait] = OrderedDict()
_SOURCES = (
    Path(__file__).resolve().parent,
    Path(__file__).resolve().parent / "gait",
    Path(__file__).resolve().parents[1] / "dynamics",
)


def _code_fingerprint(model: dyn.Model) -> str:
    """A hash of everything a prepared gait depends on: the gait and dynamics code and the robot."""
    h = hashlib.sha1()
    for folder in _SOURCES:
        for f in sorted(folder.glob("*.py")):
            h.update(f.read_bytes())
    h.update(model.body_kin.tobytes())
    h.update(model.topology.tobytes())
    return h.hexdigest()[:16]


def default_cache_dir() -> Path:
    """``$RH1_WALK_CACHE``, else ``~/.cache/rh1_walk``: where prepared gaits are kept between runs."""
    env = os.environ.get("RH1_WALK_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "rh1_walk"


class GaitSampler:
    """Draws gait parameters from the configured ranges (on a grid) and caches prepared gaits.

    The cache is shared by every environment of the process (a ``SyncVectorEnv`` of 8 generates
    each gait once); prepared gaits are never modified after they are built.
    """

    def __init__(self, config: EnvConfig, model: dyn.Model, base: GaitParams | None = None) -> None:
        self.config = config
        self.model = model
        self.base = GaitParams.from_yaml() if base is None else base
        self._cache = _SHARED_CACHE
        d = config.gait_cache_dir
        self.disk = None if d is False or d == "" else (default_cache_dir() if d is None else Path(d)) / "gaits"
        self._fingerprint = _code_fingerprint(model) if self.disk is not None else ""

    def draw(self, rng: np.random.Generator) -> GaitParams:
        r = self.config.gait_ranges
        lo, hi = r["n_steps"]
        values: dict[str, Any] = {"n_steps": int(rng.integers(int(lo), int(hi) + 1))}
        for key in ("step_length", "step_width", "turn_per_step"):
            a, b = r[key]
            values[key] = self._snap(key, float(rng.uniform(a, b)))
        return self.base.replace(**values)

    def _snap(self, key: str, x: float) -> float:
        """x on the configured grid of ``key``, inside its range."""
        a, b = self.config.gait_ranges[key]
        step = self.config.gait_grid.get(key, 0.0)
        if step > 0:
            x = float(np.clip(round(x / step) * step, a, b))
        return round(x, 12)

    def get(self, params: GaitParams) -> PreparedGait:
        hit = self._cache.get(params)
        if hit is not None:
            self._cache.move_to_end(params)
            return hit
        prepared = self._load(params)
        if prepared is None:
            prepared = PreparedGait.build(generate_reference(params, self.model), self.model)
            self._save(params, prepared)
        self._cache[params] = prepared
        while len(self._cache) > self.config.gait_cache_size:
            self._cache.popitem(last=False)
        return prepared

    def _path(self, params: GaitParams) -> Path:
        key = hashlib.sha1(repr(sorted(params.to_dict().items())).encode() + self._fingerprint.encode()).hexdigest()
        return self.disk / f"{key[:24]}.pkl"

    def _load(self, params: GaitParams) -> PreparedGait | None:
        """A prepared gait written by an earlier run with the same code and robot, if any."""
        if self.disk is None:
            return None
        path = self._path(params)
        try:
            with open(path, "rb") as fh:
                prepared = pickle.load(fh)
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError):
            return None
        return prepared if isinstance(prepared, PreparedGait) and prepared.ref.params == params else None

    def _save(self, params: GaitParams, prepared: PreparedGait) -> None:
        if self.disk is None:
            return
        try:
            self.disk.mkdir(parents=True, exist_ok=True)
            path = self._path(params)
            tmp = path.with_suffix(f".{os.getpid()}.tmp")
            with open(tmp, "wb") as fh:
                pickle.dump(prepared, fh, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(tmp, path)  # atomic: a concurrent reader sees the old file or the new one
        except OSError:
            pass  # a read-only home: the in-memory cache still works

    def prefill(self) -> int:
        """Prepare every gait of the configured grid (``n_steps`` × length × width × turn); returns how many."""
        r, g = self.config.gait_ranges, self.config.gait_grid
        axes = {}
        for key in ("step_length", "step_width", "turn_per_step"):
            a, b = r[key]
            step = g.get(key, 0.0)
            points = [a, b] if step <= 0 else np.arange(a, b + step, step)
            axes[key] = sorted({self._snap(key, float(x)) for x in points})
        count = 0
        for n in range(int(r["n_steps"][0]), int(r["n_steps"][1]) + 1):
            for sl in axes["step_length"]:
                for sw in axes["step_width"]:
                    for tp in axes["turn_per_step"]:
                        self.get(self.base.replace(n_steps=n, step_length=sl, step_width=sw, turn_per_step=tp))
                        count += 1
        return count


OBS_LAYOUT: tuple[tuple[str, int, str], ...] = (
    ("joint_pos", 21, "joint angles θ (rad), model.joint_names order"),
    ("joint_vel", 21, "joint rates θ̇ (rad/s)"),
    ("gravity", 3, "gravity direction in the pelvis frame (unit vector)"),
    ("base_lin_vel", 3, "pelvis linear velocity, pelvis frame (m/s)"),
    ("base_ang_vel", 3, "pelvis angular velocity, pelvis frame (rad/s)"),
    ("base_height", 1, "pelvis height above the floor (m)"),
    ("com", 3, "COG: x, y relative to the stance sole in its frame; z above the floor (m)"),
    ("zmp", 2, "measured ZMP relative to the stance sole, stance-sole frame (m; 0 off the floor)"),
    ("foot_force", 2, "vertical floor force on the left and right foot / m g"),
    ("phase", 2, "gait stride phase φ: sin 2πφ, cos 2πφ"),
    ("next_steps", 6, "next two footsteps (x, y, yaw) relative to the stance sole, yaw wrapped to (−π, π]"),
    ("ref_com_ahead", 8, "reference COG (x, y) now and at +0.1, +0.2, +0.4 s, stance-sole frame"),
    ("ref_zmp_ahead", 8, "reference ZMP (x, y) now and at +0.1, +0.2, +0.4 s, stance-sole frame"),
    ("ref_joint_pos", 21, "reference joint angles now (rad)"),
)


def observation_structure() -> dict[str, slice]:
    out, k = {}, 0
    for name, n, _ in OBS_LAYOUT:
        out[name] = slice(k, k + n)
        k += n
    return out


OBS_SIZE = sum(n for _, n, _ in OBS_LAYOUT)


class WalkCore:
    """N walking robots with their reference gaits: reset, act, observe, reward, terminate.

    The references of the N robots live in padded arrays (N, T_max, …) so that every lookup
    is one fancy index over all robots.
    """

    def __init__(self, num_envs: int, config: EnvConfig, parallel: bool = True) -> None:
        self.config = config
        self.num_envs = N = int(num_envs)
        self.sim = make_simulator(config.backend, N, config=config.sim_config, parallel=parallel)
        self.model = m = self.sim.model
        self.nj = m.njoints
        self.n_action = self.nj  # the action: one number per joint
        leg = leg_mask(m)
        if config.action_mode == "torque":
            self.sim.set_pd_gains(0.0, 0.0)
        else:
            self.sim.set_pd_gains(
                np.where(leg, config.kp_leg, config.kp_upper), np.where(leg, config.kd_leg, config.kd_upper)
            )
        self.sampler = GaitSampler(config, m)
        self.control_dt = 1.0 / config.control_frequency
        self.n_sub = max(1, round(self.control_dt / self.sim.dt))
        self.ref_dt = self.sampler.base.dt
        self.chunks = max(1, min(self.n_sub, round(self.control_dt / self.ref_dt)))
        self.gaits: list[PreparedGait | None] = [None] * N
        self.t0 = np.zeros(N)  # sim time at reset
        self.prev_com = np.zeros((N, 3))
        self.lead = 0.02  # s, as the scripted controller
        self._mid = 0.5 * (m.q_lower + m.q_upper)
        self._half = 0.5 * (m.q_upper - m.q_lower)
        self._pose = crouched_configuration(m)[7:]  # the nominal standing pose (action_mode pose)
        if config.reference_init != (0.0, 0.0):
            raise EnvConfigError("reference_init: Rh1Walk-v0 starts every episode at its gait's start; use Rh1Walk-v1")
        if config.capture_point_gain > 0.0:
            raise EnvConfigError("capture_point.gain: Rh1Walk-v0 replays a precomputed gait; use Rh1Walk-v1")
        if config.step_action > 0.0 or config.step_action_deadband > 0.0:
            raise EnvConfigError("step_action: Rh1Walk-v0 replays a precomputed gait; use Rh1Walk-v1")
        if config.gait_timing:
            raise EnvConfigError(
                "gait.timing: Rh1Walk-v0 replays gaits of configs/gait.yaml's timing; "
                "use Rh1Walk-v1 (or edit that file)"
            )
        self.mg = m.total_mass * float(np.linalg.norm(m.gravity))
        self._rows = np.arange(N)
        self._T = np.ones(N, dtype=np.int64)
        self._duration = np.zeros(N)
        self._alloc(1)
        s = observation_structure()
        self._s = s
        self._ahead = np.array([round(d / self.ref_dt) for d in LOOKAHEAD])
        self._lead_k = round(self.lead / self.ref_dt)
        self._back_k = round(self.control_dt / self.ref_dt)
        self._chunk_k = np.array([round(c * self.control_dt / self.chunks / self.ref_dt) for c in range(self.chunks)])
        self._ahead = self._ahead.astype(np.int64)
        self._weights = np.array([config.reward_weights[t] for t in REWARD_TERMS])
        self._scales = np.array([config.reward_scales[t] for t in SCALED_TERMS[:4]])
        self._obs = np.zeros((N, OBS_SIZE))
        self._terms = np.zeros((N, len(REWARD_TERMS)))
        self._reward = np.zeros(N)
        self._terminated = np.zeros(N, dtype=bool)
        self._fallen = np.zeros(N, dtype=bool)
        self._tilt = np.zeros(N)
        self._push_rng: list[np.random.Generator | None] = [None] * N
        self._next_push = np.full(N, np.inf)
        self.pushes = np.zeros(N, dtype=np.int64)  # pushes so far in each robot's episode

    def _alloc(self, T: int) -> None:
        """(Re)size the padded reference buffers to T samples, keeping what they hold."""
        N, nj = self.num_envs, self.nj
        new = {
            "q": np.zeros((N, T, nj)),
            "tau": np.zeros((N, T, nj)),
            "com": np.zeros((N, T, 3)),
            "zmp": np.zeros((N, T, 2)),
            "stance": np.zeros((N, T), dtype=np.int64),
            "phase": np.zeros((N, T)),
            "steps": np.zeros((N, T, 2, 3)),
            "sole": np.zeros((N, T, 2, 2)),
        }
        old = getattr(self, "_ref", None)
        if old is not None:
            t = old["q"].shape[1]
            for k, a in old.items():
                new[k][:, :t] = a
                new[k][:, t:] = a[:, t - 1 : t]
        self._ref = new

    # -- time and reference lookups ------------------------------------------------
    def elapsed(self) -> Array:
        return self.sim.time - self.t0

    def _k(self, offset: Array | int = 0) -> NDArray:
        """Reference sample index of every robot at its current time (+ offset samples), clamped."""
        k = np.rint(self.elapsed() / self.ref_dt).astype(np.int64) + offset
        return np.clip(k, 0, self._T - 1)

    # -- reset ------------------------------------------------------------------------
    def reset_robot(self, i: int, rng: np.random.Generator, gait: GaitParams | dict | None = None) -> None:
        if gait is None:
            params = self.sampler.draw(rng)
        elif isinstance(gait, GaitParams):
            params = gait
        elif isinstance(gait, dict):
            params = self.sampler.base.replace(**gait)
        else:
            raise ValueError(f"options['gait'] must be a GaitParams or a dict of its fields, got {type(gait).__name__}")
        if abs(params.dt - self.ref_dt) > 1e-12:
            raise ValueError(f"options['gait'].dt must be {self.ref_dt} (the environment's reference step)")
        g = self.sampler.get(params)
        self.gaits[i] = g
        ref = g.ref
        T = len(ref)
        if T > self._ref["q"].shape[1]:
            self._alloc(T)
        R = self._ref
        for key, src in (
            ("q", ref.q[:, 7:]),
            ("tau", g.tau_ff),
            ("com", ref.com),
            ("zmp", ref.zmp),
            ("stance", g.stance),
            ("phase", g.stride_phase),
            ("steps", g.next_steps),
            ("sole", g.ref_sole),
        ):
            R[key][i, :T] = src
            R[key][i, T:] = src[-1]
        self._T[i] = T
        self._duration[i] = ref.duration
        m = self.model
        noise = self.config.reset_noise_scale
        q = ref.q[0].copy()
        q[7:] = np.clip(q[7:] + rng.uniform(-noise, noise, self.nj), m.q_lower, m.q_upper)
        v = np.zeros(m.nv)
        v[6:] = rng.uniform(-noise, noise, self.nj)
        self.sim.reset_robot_on_floor(i, q, v)
        self.t0[i] = self.sim.time[i]
        self.prev_com[i] = self.sim.com()[i]
        # pushes: their own stream, drawn from the reset's generator (same seed, same pushes)
        self._push_rng[i] = np.random.default_rng(rng.integers(2**63))
        lo, hi = self.config.push_interval
        self._next_push[i] = self._push_rng[i].uniform(lo, hi) if self.config.push_impulse[1] > 0 else np.inf
        self.pushes[i] = 0

    def _push_due(self) -> None:
        """Start the pushes that are due: a horizontal force J / duration on the pelvis COG in a
        uniformly drawn direction, J drawn from ``push_impulse``; the next one ``push_interval`` later."""
        cfg = self.config
        due = np.flatnonzero(self.elapsed() >= self._next_push - 1e-9)
        for i in due:
            g = self._push_rng[i]
            J = g.uniform(*cfg.push_impulse)
            a = g.uniform(0.0, 2.0 * np.pi)
            f = J / cfg.push_duration * np.array([np.cos(a), np.sin(a), 0.0])
            self.sim.push(0, f, duration=cfg.push_duration, robots=[int(i)])
            self._next_push[i] += g.uniform(*cfg.push_interval)
            self.pushes[i] += 1

    # -- stepping ---------------------------------------------------------------------------
    def apply(self, actions: Array) -> NDArray:
        """One control period for every robot in one compiled call; returns the divergence flags.

        The reference advances inside the period: ``chunks`` piecewise-constant targets (one per
        reference sample, 5 ms) drive the substeps.
        """
        cfg = self.config
        if cfg.push_impulse[1] > 0:
            self._push_due()
        a = np.clip(actions, -1.0, 1.0)
        k = self._k()[None, :] + self._chunk_k[:, None]  # (chunks, N)
        k = np.minimum(k, self._T[None, :] - 1)
        rows = self._rows[None, :]
        if cfg.action_mode == "torque":
            tau = np.broadcast_to(self.model.effort_limit * a, (self.chunks, self.num_envs, self.nj))
            return self.sim.step(np.ascontiguousarray(tau), self.n_sub, np.zeros_like(tau))
        tau = self._ref["tau"][rows, k] if cfg.feedforward else np.zeros((self.chunks, self.num_envs, self.nj))
        if cfg.action_mode == "residual":
            kt = np.minimum(k + self._lead_k, self._T[None, :] - 1)
            target = self._ref["q"][rows, kt] + cfg.residual_scale * a[None]
        elif cfg.action_mode == "pose":
            target = np.broadcast_to(self._pose + cfg.residual_scale * a, tau.shape).copy()
        else:
            target = np.broadcast_to(self._mid + self._half * a, tau.shape).copy()
        return self.sim.step(tau, self.n_sub, target)

    # -- observation and reward -------------------------------------------------------------
    def evaluate(self, diverged: NDArray | None = None) -> tuple[Array, Array, NDArray, NDArray, dict]:
        """Observations (N, OBS_SIZE), rewards, terminated, truncated and info arrays, all robots
        in one compiled call (``rh1_env._kernels``). Also moves the progress term's reference
        point (the previous COG) on."""
        N, R_, cfg = self.num_envs, self._ref, self.config
        diverged = np.zeros(N, dtype=bool) if diverged is None else diverged
        k = self._k()
        obs = self._obs
        observe_reward_kernel(
            self.sim.states,
            self.sim.measurements,
            self.model.nq,
            self.model.nv,
            2,
            R_["q"],
            R_["com"],
            R_["zmp"],
            R_["stance"],
            R_["phase"],
            R_["steps"],
            R_["sole"],
            self._T,
            k,
            self._ahead,
            self._back_k,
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
            obs,
            self._terms,
            self._reward,
            self._terminated,
            self._fallen,
            self._tilt,
        )
        truncated = (self.elapsed() >= self._duration - 1e-9) & ~self._terminated
        q = self.sim.q
        info = {f"reward_{t}": self._terms[:, j].copy() for j, t in enumerate(REWARD_TERMS)}
        info.update(
            {
                "tilt": self._tilt.copy(),
                "fallen": self._fallen.copy(),
                "diverged": diverged.copy(),
                "time": self.elapsed(),
                "x_position": q[:, 0].copy(),
                "y_position": q[:, 1].copy(),
                "pushes": self.pushes.copy(),
            }
        )
        return obs.copy(), self._reward.copy(), self._terminated.copy(), truncated, info
