"""Kinematic limits of the reference gaits: the limit fields of GaitParams and the reachability guard of
generate_reference.

Oracles are independent of the IK's own residuals: forward kinematics and the whole-body COG of
``dynamics`` (checked against Pinocchio elsewhere) against the pattern's targets, the URDF's joint
position and velocity limits, and the footstep geometry.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import dynamics as dyn
import rh1_env  # noqa: F401  (registers Rh1Walk-v0)
from rh1_env.gait import FootstepPlan, GaitConfigError, GaitParams, plan_footsteps
from rh1_env.gait.reference import ReferenceGait, generate_reference, reference_from_plan, sole_transforms

DEFAULT = GaitParams()
LEG_MARGIN = 0.02  # rad: the margin from the URDF limits the defaults were measured with (docs/gait.md)


@pytest.fixture(scope="module")
def rh1() -> dyn.Model:
    return dyn.rh1_model()


def side_step_plan(p: GaitParams) -> FootstepPlan:
    """A side-stepping plan: the mid-path moves ``p.step_length`` to the left per step, the feet face +x.

    The straight plan along x (feet at (x, ±w/2), ZMP between the soles) mapped by (x, y) → (x0, x + y):
    a linear map, so the ZMP stays the same convex combination of the sole centres and the swing
    interpolation stays the same; the leading (left) foot lands step_width + step_length from the other.
    """
    plan = plan_footsteps(p)

    def pos(a: np.ndarray) -> np.ndarray:
        b = np.array(a, dtype=float)
        b[:, 1], b[:, 0] = a[:, 0] + a[:, 1] - p.x0, p.x0
        return b

    def vel(a: np.ndarray) -> np.ndarray:
        b = np.array(a, dtype=float)
        b[:, 1], b[:, 0] = a[:, 0] + a[:, 1], 0.0
        return b

    return dataclasses.replace(
        plan,
        zmp_ref=pos(plan.zmp_ref),
        left=pos(plan.left),
        right=pos(plan.right),
        left_vel=vel(plan.left_vel),
        right_vel=vel(plan.right_vel),
    )


def reach_report(model: dyn.Model, ref: ReferenceGait, every: int = 4) -> tuple[np.ndarray, float, float]:
    """How well ref.q realises its targets, by forward kinematics every ``every`` samples: the worst COG miss (m),
    sole position miss (m) and sole orientation miss (rad); the leg joints' smallest distance to their URDF
    position limits (rad); the largest leg joint speed as a fraction of its URDF velocity limit."""
    data = model.create_data()
    soles = {"l_sole": sole_transforms(ref.left), "r_sole": sole_transforms(ref.right)}
    worst = np.zeros(3)
    for k in range(0, len(ref), every):
        com = dyn.center_of_mass(model, data, ref.q[k])  # runs the forward kinematics too
        worst[0] = max(worst[0], np.linalg.norm(com - ref.com[k]))
        for name, target in soles.items():
            g = data.oMf[model.frame_id(name)]
            worst[1] = max(worst[1], np.linalg.norm(g[:3, 3] - target[k, :3, 3]))
            worst[2] = max(worst[2], np.linalg.norm(dyn.lie.log_so3(target[k, :3, :3] @ g[:3, :3].T)))
    leg = np.array([("hip" in n or "knee" in n or "ankle" in n) for n in model.joint_names])
    qj = ref.joint_positions[:, leg]
    margin = float(np.minimum(qj - model.q_lower[leg], model.q_upper[leg] - qj).min())
    speed = float((np.abs(ref.joint_velocities[:, leg]) / model.velocity_limit[leg]).max())
    return worst, margin, speed


def assert_reached(model: dyn.Model, ref: ReferenceGait, tol: float = 1e-3, every: int = 4) -> None:
    """Forward kinematics of ref.q meets the COG and sole targets; leg joints keep LEG_MARGIN inside their
    URDF limits; joint speeds stay under the URDF velocity limits."""
    worst, margin, speed = reach_report(model, ref, every)
    assert np.all(worst <= tol), worst
    assert margin >= LEG_MARGIN - 1e-3, margin
    assert speed <= 1.0, speed


# ------------------------------------------------------------------------------------------------ at the limits

AT_LIMITS = {
    "forward": dict(step_length=DEFAULT.max_step_length),
    "backward": dict(step_length=-DEFAULT.max_step_length),
    "forward_fast": dict(step_length=DEFAULT.max_step_length, t_single=DEFAULT.min_t_single),
    "turn_in_place": dict(step_length=0.0, turn_per_step=DEFAULT.max_turn_per_step),
    "turn_right_fast": dict(
        step_length=DEFAULT.max_step_length - 0.5 * DEFAULT.step_width * DEFAULT.max_turn_per_step,
        turn_per_step=-DEFAULT.max_turn_per_step,
        t_single=DEFAULT.min_t_single,
    ),
}


@pytest.mark.parametrize("name", sorted(AT_LIMITS))
def test_a_gait_at_the_limits_is_generated_and_reached(rh1: dyn.Model, name: str) -> None:
    p = DEFAULT.replace(n_steps=4, **AT_LIMITS[name])
    ref = generate_reference(p, rh1)  # the guard is on: it must not fire
    assert_reached(rh1, ref)


@pytest.mark.parametrize("t_single", [DEFAULT.t_single, DEFAULT.min_t_single])
def test_a_side_step_at_the_limit_is_reached(rh1: dyn.Model, t_single: float) -> None:
    p = DEFAULT.replace(
        n_steps=4,
        step_length=DEFAULT.max_side_step,  # of the straight plan mapped sideways
        max_step_length=max(DEFAULT.max_step_length, DEFAULT.max_side_step),
        first_swing="left",
        t_single=t_single,
    )
    plan = side_step_plan(p)
    spread = plan.left[:, 1] - plan.right[:, 1]
    assert spread.max() == pytest.approx(p.step_width + p.max_side_step)  # the leading foot lands wide
    assert np.ptp(plan.left[:, 3]) == 0.0 and np.ptp(plan.left[:, 0]) == 0.0  # feet face +x, no forward motion
    # (the trailing foot of this mid-path pattern lands step_width − side_step from the other, here through
    # it: the IK has no self-collision, so this checks the legs' reach of the wide stance, nothing more)
    ref = reference_from_plan(plan, rh1)
    assert_reached(rh1, ref)
    assert ref.com[-1, 1] == pytest.approx(0.5 * (plan.left[-1, 1] + plan.right[-1, 1]), abs=0.01)


# ---------------------------------------------------------------------------------------- beyond the limits


@pytest.mark.parametrize(
    ("changes", "pattern"),
    [
        ({"step_length": 5.0}, r"^gait\.step_length = 5 m is beyond gait\.max_step_length = 0\.21 m \(what the legs"),
        ({"step_length": -0.25}, r"^gait\.step_length = -0\.25 m is beyond gait\.max_step_length = 0\.21 m"),
        ({"turn_per_step": 0.5}, r"^gait\.turn_per_step = 0\.5 rad is beyond gait\.max_turn_per_step = 0\.35 rad"),
        ({"step_length": 0.2, "turn_per_step": 0.3}, r"^gait\.step_length = 0\.2 m with gait\.turn_per_step = 0\.3.*"),
        ({"t_single": 0.4}, r"^gait\.t_single = 0\.4 s is shorter than gait\.min_t_single = 0\.5 s"),
        ({"turn_per_step": 2.0}, r"^gait\.turn_per_step must be within"),  # the hard cap π/4 first
        ({"max_step_length": 0.0}, r"^gait\.max_step_length must be > 0"),
        ({"max_side_step": -0.1}, r"^gait\.max_side_step must be > 0"),
        ({"max_turn_per_step": 1.0}, r"^gait\.max_turn_per_step must be <= π/4"),
        ({"min_t_single": 0.001}, r"^gait\.min_t_single must be >= dt"),
        ({"min_t_single": "slow"}, r"^gait\.min_t_single must be a number"),
    ],
)
def test_beyond_the_limits_raises_naming_the_field_and_the_limit(changes: dict, pattern: str) -> None:
    with pytest.raises(GaitConfigError, match=pattern):
        DEFAULT.replace(**changes)
    with pytest.raises(GaitConfigError, match=pattern):
        GaitParams(**changes)


def test_the_limits_bound_what_is_accepted() -> None:
    """Just inside every limit is accepted, just outside is not; a raised limit lets a longer step through."""
    eps = 1e-6
    GaitParams(step_length=DEFAULT.max_step_length, turn_per_step=0.0)
    GaitParams(step_length=0.0, turn_per_step=-DEFAULT.max_turn_per_step)
    GaitParams(t_single=DEFAULT.min_t_single)
    with pytest.raises(GaitConfigError, match=r"^gait\.step_length"):
        GaitParams(step_length=DEFAULT.max_step_length + eps)
    with pytest.raises(GaitConfigError, match=r"^gait\.turn_per_step"):
        GaitParams(step_length=0.0, turn_per_step=DEFAULT.max_turn_per_step + eps)
    assert GaitParams(step_length=0.3, max_step_length=0.4).step_length == 0.3
    assert GaitParams(turn_per_step=math.pi / 4, max_turn_per_step=math.pi / 4, step_length=0.0).turn_per_step > 0.78


def test_check_step_for_a_planner() -> None:
    p = DEFAULT
    p.check_step(0.2, 0.0, 0.0, t_single=0.5)
    p.check_step(0.0, p.max_side_step, 0.0, swing="left")  # the leading foot lands wide: fine
    p.check_step(0.0, 0.0, 0.0, swing="right")  # the trailing foot closes to step_width
    with pytest.raises(GaitConfigError, match=r"^gait\.side_step = 0\.1 m lands the trailing foot"):
        p.check_step(0.0, 0.1, 0.0, swing="right")
    with pytest.raises(GaitConfigError, match=r"^gait\.side_step = -0\.3 m is beyond gait\.max_side_step = 0\.22 m"):
        p.check_step(0.0, -0.3)
    with pytest.raises(GaitConfigError, match=r"^gait\.t_single = 0\.45 s is shorter than gait\.min_t_single"):
        p.check_step(0.1, t_single=0.45)
    with pytest.raises(GaitConfigError, match=r"^gait\.step_length must be finite"):
        p.check_step(float("nan"))
    with pytest.raises(GaitConfigError, match=r"^gait\.swing must be one of"):
        p.check_step(0.0, 0.05, swing="middle")


def test_yaml_beyond_the_limits_names_the_field(tmp_path: Path) -> None:
    f = tmp_path / "gait.yaml"
    f.write_text("step_length: 0.3\n")
    with pytest.raises(GaitConfigError, match=r"^gait\.step_length = 0\.3 m is beyond gait\.max_step_length = 0\.21"):
        GaitParams.from_yaml(f)
    f.write_text("step_length: 0.3\nmax_step_length: 0.2\n")
    with pytest.raises(GaitConfigError, match=r"gait\.max_step_length = 0\.2 m"):
        GaitParams.from_yaml(f)
    f.write_text("max_turn_per_step: -0.2\n")
    with pytest.raises(GaitConfigError, match=r"^gait\.max_turn_per_step must be > 0"):
        GaitParams.from_yaml(f)


def test_v0_reset_with_an_unreachable_gait_raises() -> None:
    env = gym.make("Rh1Walk-v0")
    try:
        with pytest.raises(
            GaitConfigError, match=r"^gait\.step_length = 5 m is beyond gait\.max_step_length = 0\.21 m"
        ):
            env.reset(seed=0, options={"gait": {"step_length": 5.0}})
        with pytest.raises(GaitConfigError, match=r"^gait\.turn_per_step = 0\.6 rad .* gait\.max_turn_per_step"):
            env.reset(seed=0, options={"gait": {"turn_per_step": 0.6, "step_length": 0.0}})
    finally:
        env.close()


# ------------------------------------------------------------------------------------------------- the guard


@pytest.mark.parametrize(
    ("changes", "field", "joint_or_residual"),
    [
        ({"step_width": 0.4}, r"gait\.step_width = 0\.4 m is beyond what the legs reach", "ankle_roll on its"),
        ({"com_height": 0.75}, r"gait\.com_height = 0\.75 m is beyond what the legs reach", "knee_pitch on its lower"),
        ({"com_height": 0.4}, r"gait\.com_height = 0\.4 m is below what the legs reach", "on its"),
        (
            {"step_length": 0.26, "max_step_length": 0.5},
            r"gait\.step_length = 0\.26 m .*gait\.max_step_length = 0\.5",
            "ankle",
        ),
    ],
)
def test_the_guard_catches_what_the_static_limits_let_through(
    rh1: dyn.Model, changes: dict, field: str, joint_or_residual: str
) -> None:
    """Gaits no static limit refuses but the legs cannot make: the guard names the field, the joint or residual
    and the time; unchecked, forward kinematics shows the pattern is a clamped best effort (the oracle)."""
    p = DEFAULT.replace(n_steps=4, **changes)  # accepted: no static limit covers it
    with pytest.raises(GaitConfigError, match=f"^{field}") as info:
        generate_reference(p, rh1)
    assert joint_or_residual in str(info.value) and "the IK misses its targets at t = " in str(info.value)
    # the oracle: unchecked, the pattern really is a clamped best effort (FK misses a target or a leg
    # joint sits on its URDF limit)
    ref = generate_reference(p, rh1, check_reach=False)
    worst, margin, speed = reach_report(rh1, ref)
    assert worst.max() > 1e-3 or margin < LEG_MARGIN - 1e-3 or speed > 1.0, (worst, margin, speed)
    leg = np.array([("hip" in n or "knee" in n or "ankle" in n) for n in rh1.joint_names])
    qj = ref.joint_positions[:, leg]
    on_limit = np.minimum(qj - rh1.q_lower[leg], rh1.q_upper[leg] - qj).min() <= 2e-3
    data = rh1.create_data()
    miss = 0.0
    for k in range(0, len(ref), 2):
        dyn.forward_kinematics(rh1, data, ref.q[k])
        for name, poses in (("l_sole", ref.left), ("r_sole", ref.right)):
            target = sole_transforms(poses[k : k + 1])[0]
            g = data.oMf[rh1.frame_id(name)]
            miss = max(miss, float(np.linalg.norm(dyn.lie.log_so3(target[:3, :3] @ g[:3, :3].T))))
            miss = max(miss, float(np.linalg.norm(g[:3, 3] - target[:3, 3])))
    assert on_limit or miss > 1e-3


V0_CORNERS = list(itertools.product([0.06, 0.16], [0.17, 0.20], [-0.15, 0.0, 0.15]))


@pytest.mark.parametrize(("step_length", "step_width", "turn"), V0_CORNERS)
def test_the_guard_is_silent_on_the_v0_ranges(
    rh1: dyn.Model, step_length: float, step_width: float, turn: float
) -> None:
    """The corners of configs/env.yaml's gait ranges (n_steps 8); the whole 168-gait grid is in docs/gait.md.
    The guard stays silent, and rightly: forward kinematics of the pattern meets its COG and sole targets within
    1 mm, the legs keep their margin from the URDF limits and their speeds under the URDF's."""
    p = DEFAULT.replace(n_steps=8, step_length=step_length, step_width=step_width, turn_per_step=turn)
    ref = generate_reference(p, rh1)
    assert len(ref.plan.footsteps) == 8 + 3
    assert_reached(rh1, ref, every=8)


def test_the_guard_is_silent_on_the_default_gait_and_the_demo_turn(rh1: dyn.Model) -> None:
    """configs/gait.yaml's gait and the demo's 90° turn in 9 steps: generated with the guard on and reached by
    forward kinematics (assert_reached); the turn ends at π/2 (10° per step)."""
    assert_reached(rh1, generate_reference(GaitParams.from_yaml(), rh1), every=8)
    ref = generate_reference(GaitParams.from_yaml().replace(n_steps=9, turn_per_step=math.pi / 18), rh1)
    assert_reached(rh1, ref, every=8)
    assert ref.plan.footsteps[-1].yaw == pytest.approx(math.pi / 2)
