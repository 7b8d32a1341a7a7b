"""Gait parameters: one frozen, validated record, loaded from ``configs/gait.yaml``.

Every field is checked when a :class:`GaitParams` is built (directly, from a mapping, from YAML
or by :meth:`GaitParams.replace`); a bad value raises :class:`GaitConfigError` whose message
starts with ``gait.<field>``. Units are SI; angles are radians.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import yaml

__all__ = ["CONFIG_DIR", "DEFAULT_GAIT_YAML", "GaitConfigError", "GaitParams"]

CONFIG_DIR = Path(__file__).resolve().parents[2] / "configs"
DEFAULT_GAIT_YAML = CONFIG_DIR / "gait.yaml"

SWING_PROFILES = ("cycloid", "quintic")
SIDES = ("left", "right")
MAX_TURN_PER_STEP = math.pi / 4


class GaitConfigError(ValueError):
    """A gait parameter is missing, unknown, of the wrong type or out of range (the message names it)."""


def _number(value: Any, name: str) -> float:
    """``value`` as a finite float; numeric strings are accepted (PyYAML reads ``1.0e5`` as a string)."""
    if isinstance(value, bool):
        raise GaitConfigError(f"gait.{name} must be a number, got bool {value!r}")
    if isinstance(value, str):
        try:
            out = float(value.strip())
        except ValueError:
            raise GaitConfigError(f"gait.{name} must be a number, got string {value!r}") from None
    elif isinstance(value, numbers.Real):  # int, float and numpy scalars
        out = float(value)
    else:
        raise GaitConfigError(f"gait.{name} must be a number, got {type(value).__name__} {value!r}")
    if not math.isfinite(out):
        raise GaitConfigError(f"gait.{name} must be finite, got {value!r}")
    return out


def _integer(value: Any, name: str) -> int:
    """``value`` as an int; integral floats and numeric strings (``"20"``, ``"2.0e1"``) are accepted."""
    x = _number(value, name)
    if x != round(x):
        raise GaitConfigError(f"gait.{name} must be an integer, got {value!r}")
    return round(x)


def _text(value: Any, name: str, choices: tuple[str, ...]) -> str:
    if not isinstance(value, str):
        raise GaitConfigError(f"gait.{name} must be one of {list(choices)}, got {type(value).__name__} {value!r}")
    v = value.strip().lower()
    if v not in choices:
        raise GaitConfigError(f"gait.{name} must be one of {list(choices)}, got {value!r}")
    return v


@dataclass(frozen=True)
class GaitParams:
    """Parameters of a ZMP-preview walking pattern (Kajita et al., ICRA 2003).

    Geometry: the feet are placed at ±``step_width``/2 around a mid-path that advances
    ``step_length`` per step and turns ``turn_per_step`` per step (+ = left); the walk starts
    with both feet side by side around the mid-feet pose (``x0``, ``y0``, ``yaw0``) on the floor.
    Timing: ``t_start`` standstill, one double support ``t_double`` to shift the ZMP onto the
    first stance foot, then per step single support ``t_single`` + double support ``t_double``,
    ``n_steps`` steps plus one closing step, then ``t_end`` standstill.
    ``com_height`` is the cart-table height z_c, ``dt`` the sample time of every trajectory
    and ``preview_time`` the preview horizon of the controller.

    Kinematic limits (measured at the default ``com_height`` and timing, ``docs/gait.md``, "Kinematic
    limits"): ``max_step_length`` bounds |``step_length``| forward or backward (and the outer foot's
    advance in a turn, |step_length| + step_width/2·|turn_per_step|), ``max_side_step`` the lateral
    advance of the mid-path in one step (the leading foot lands step_width + side_step from the other),
    ``max_turn_per_step`` (≤ π/4) bounds |``turn_per_step``|, ``min_t_single`` is the shortest single
    support a planner may use (≥ dt, ≤ t_single). :meth:`check_step` checks one commanded step.
    """

    n_steps: int = 20
    step_length: float = 0.16
    step_width: float = 0.18
    turn_per_step: float = 0.0
    step_height: float = 0.04
    t_single: float = 0.7
    t_double: float = 0.15
    t_start: float = 1.6
    t_end: float = 1.6
    com_height: float = 0.66
    dt: float = 0.005
    preview_time: float = 1.6
    swing_profile: str = "cycloid"
    first_swing: str = "right"
    foot_length: float = 0.22
    foot_width: float = 0.13
    x0: float = 0.0
    y0: float = 0.0
    yaw0: float = 0.0
    max_step_length: float = 0.21
    max_side_step: float = 0.22
    max_turn_per_step: float = 0.35
    min_t_single: float = 0.5

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "n_steps", _integer(self.n_steps, "n_steps"))
        for f in fields(self):
            if f.name in ("n_steps", "swing_profile", "first_swing"):
                continue
            set_(self, f.name, _number(getattr(self, f.name), f.name))
        set_(self, "swing_profile", _text(self.swing_profile, "swing_profile", SWING_PROFILES))
        set_(self, "first_swing", _text(self.first_swing, "first_swing", SIDES))

        if self.n_steps < 1:
            raise GaitConfigError(f"gait.n_steps must be >= 1, got {self.n_steps}")
        for name in ("t_single", "t_double", "com_height", "dt", "preview_time", "foot_length", "foot_width"):
            if getattr(self, name) <= 0.0:
                raise GaitConfigError(f"gait.{name} must be > 0, got {getattr(self, name):g}")
        for name in ("t_start", "t_end", "step_height"):
            if getattr(self, name) < 0.0:
                raise GaitConfigError(f"gait.{name} must be >= 0, got {getattr(self, name):g}")
        if self.step_width < self.foot_width:
            raise GaitConfigError(
                f"gait.step_width must be >= foot_width ({self.foot_width:g}) so the feet do not overlap, "
                f"got {self.step_width:g}"
            )
        if abs(self.turn_per_step) > MAX_TURN_PER_STEP:
            raise GaitConfigError(
                f"gait.turn_per_step must be within ±{MAX_TURN_PER_STEP:.4f} rad (45°), got {self.turn_per_step:g}"
            )
        for name in ("max_step_length", "max_side_step", "max_turn_per_step", "min_t_single"):
            if getattr(self, name) <= 0.0:
                raise GaitConfigError(f"gait.{name} must be > 0, got {getattr(self, name):g}")
        if self.max_turn_per_step > MAX_TURN_PER_STEP:
            raise GaitConfigError(
                f"gait.max_turn_per_step must be <= π/4 = {MAX_TURN_PER_STEP:.4f} rad (45°), "
                f"got {self.max_turn_per_step:g}"
            )
        if self.dt > min(self.t_single, self.t_double):
            raise GaitConfigError(
                f"gait.dt must be <= min(t_single, t_double) = {min(self.t_single, self.t_double):g}, got {self.dt:g}"
            )
        if self.preview_time < self.dt:
            raise GaitConfigError(f"gait.preview_time must be >= dt ({self.dt:g}), got {self.preview_time:g}")
        if self.min_t_single < self.dt:
            raise GaitConfigError(f"gait.min_t_single must be >= dt ({self.dt:g}), got {self.min_t_single:g}")
        self.check_step(self.step_length, 0.0, self.turn_per_step)

    def check_step(
        self,
        step_length: float,
        side_step: float = 0.0,
        turn: float = 0.0,
        t_single: float | None = None,
        swing: str | None = None,
    ) -> None:
        """Raise :class:`GaitConfigError` if one step is beyond the kinematic limits of these params.

        ``step_length`` (m, ± forward/backward) and ``side_step`` (m, ± left/right) are the advance of the
        mid-path in the step, in the heading frame; ``turn`` (rad) its heading change; ``t_single`` (s) its
        single support (default ``self.t_single``); ``swing`` ("left"/"right", optional) the foot that moves,
        which lands step_width + |side_step| from the other when it leads the side step and step_width −
        |side_step| when it trails (then checked against foot_width); the step_width is ``self.step_width``.
        The message starts with ``gait.<field>`` and names the limit and its value. For an online planner
        (v1): call it on each commanded step before placing it.
        """
        L, S, d = float(step_length), float(side_step), float(turn)
        ts = self.t_single if t_single is None else float(t_single)
        reach = f"what the legs reach at com_height {self.com_height:g} m, docs/gait.md 'Kinematic limits'"
        for name, x in (("step_length", L), ("side_step", S), ("turn_per_step", d), ("t_single", ts)):
            if not math.isfinite(x):
                raise GaitConfigError(f"gait.{name} must be finite, got {x!r}")
        if abs(L) > self.max_step_length:
            raise GaitConfigError(
                f"gait.step_length = {L:g} m is beyond gait.max_step_length = {self.max_step_length:g} m ({reach})"
            )
        if abs(d) > self.max_turn_per_step:
            raise GaitConfigError(
                f"gait.turn_per_step = {d:g} rad is beyond gait.max_turn_per_step = {self.max_turn_per_step:g} rad "
                f"({reach}; wider turns make the feet overlap)"
            )
        outer = abs(L) + 0.5 * self.step_width * abs(d)
        if outer > self.max_step_length + 1e-12:
            raise GaitConfigError(
                f"gait.step_length = {L:g} m with gait.turn_per_step = {d:g} rad moves the outer foot "
                f"|step_length| + step_width/2·|turn_per_step| = {outer:.4g} m, beyond gait.max_step_length = "
                f"{self.max_step_length:g} m ({reach})"
            )
        if abs(S) > self.max_side_step:
            raise GaitConfigError(
                f"gait.side_step = {S:g} m is beyond gait.max_side_step = {self.max_side_step:g} m ({reach})"
            )
        trailing = swing is not None and S != 0.0 and (_text(swing, "swing", SIDES) == "left") != (S > 0.0)
        if trailing and self.step_width - abs(S) < self.foot_width:
            raise GaitConfigError(
                f"gait.side_step = {S:g} m lands the trailing foot step_width − |side_step| = "
                f"{self.step_width - abs(S):.4g} m from the other, under gait.foot_width = {self.foot_width:g} m "
                "(the feet overlap): alternate side steps of side_step and 0"
            )
        if ts < self.min_t_single - 1e-12:
            raise GaitConfigError(
                f"gait.t_single = {ts:g} s is shorter than gait.min_t_single = {self.min_t_single:g} s "
                "(the legs' joint speeds exceed the URDF velocity limits; a slower leg may lower gait.min_t_single)"
            )

    # -- construction -------------------------------------------------------------------------------------------

    @classmethod
    def from_dict(cls, d: Mapping[str, Any] | None) -> GaitParams:
        """Build from a flat mapping of field → value; missing fields take the defaults."""
        if d is None:
            d = {}
        if not isinstance(d, Mapping):
            raise GaitConfigError(f"gait config must be a mapping of field: value, got {type(d).__name__}")
        known = [f.name for f in fields(cls)]
        unknown = sorted(str(k) for k in d if k not in known)
        if unknown:
            raise GaitConfigError(f"gait: unknown field(s) {unknown}; known fields: {known}")
        return cls(**dict(d))

    @classmethod
    def from_yaml(cls, path: str | Path | None = None) -> GaitParams:
        """Load from a YAML file (default ``configs/gait.yaml`` at the repository root)."""
        p = DEFAULT_GAIT_YAML if path is None else Path(path)
        try:
            text = p.read_text()
        except OSError as exc:
            raise GaitConfigError(f"gait config file {str(p)!r} cannot be read: {exc}") from exc
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise GaitConfigError(f"gait config file {str(p)!r} is not valid YAML: {exc}") from exc
        if data is not None and not isinstance(data, Mapping):
            raise GaitConfigError(
                f"gait config file {str(p)!r} must hold a mapping of field: value, got {type(data).__name__}"
            )
        return cls.from_dict(data)

    def replace(self, **changes: Any) -> GaitParams:
        """A validated copy with some fields changed."""
        known = {f.name for f in fields(self)}
        unknown = sorted(k for k in changes if k not in known)
        if unknown:
            raise GaitConfigError(f"gait: unknown field(s) {unknown}; known fields: {sorted(known)}")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain field → value mapping (round-trips through :meth:`from_dict`)."""
        return dataclasses.asdict(self)

    # -- derived quantities -------------------------------------------------------------------------------------

    @property
    def step_period(self) -> float:
        """Duration of one step, single + double support (s)."""
        return self.t_single + self.t_double

    @property
    def duration(self) -> float:
        """Total gait duration: start, first shift, n_steps + 1 steps (the last one closing), end (s)."""
        return self.t_start + self.t_double + (self.n_steps + 1) * self.step_period + self.t_end

    @property
    def preview_steps(self) -> int:
        """Preview horizon N = round(preview_time / dt) in samples."""
        return max(1, round(self.preview_time / self.dt))
