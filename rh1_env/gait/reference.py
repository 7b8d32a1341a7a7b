"""``ReferenceGait``: the whole-body walking pattern the rewards track and the scripted controller plays.

footsteps → ZMP reference → cart-table preview control (Kajita 2003) → COG → swing feet →
whole-body IK (``rh1_env.gait.ik``) → joint angles and rates, sampled every ``dt``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

import dynamics as dyn

from .footsteps import FootstepPlan, plan_footsteps
from .ik import solve_trajectory
from .params import GaitConfigError, GaitParams
from .preview import CartTable, PreviewController

Array = NDArray[np.float64]


def sole_transforms(poses: Array) -> Array:
    """(T, 4) rows [x, y, z, yaw] of sole frames → (T, 4, 4) world transforms (soles kept level)."""
    T = poses.shape[0]
    out = np.tile(np.eye(4), (T, 1, 1))
    c, s = np.cos(poses[:, 3]), np.sin(poses[:, 3])
    out[:, 0, 0], out[:, 0, 1], out[:, 1, 0], out[:, 1, 1] = c, -s, s, c
    out[:, :3, 3] = poses[:, :3]
    return out


def _yaw_rotations(yaw: Array) -> Array:
    R = np.tile(np.eye(3), (yaw.shape[0], 1, 1))
    c, s = np.cos(yaw), np.sin(yaw)
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1] = c, -s, s, c
    return R


def _rotvec(R: Array) -> Array:
    """log of a stack of rotations (…, 3, 3) → rotation vectors (…, 3) (MLS Prop. 2.5), for small to
    moderate angles (< π − 1e-6)."""
    cos_t = np.clip((np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    theta = np.arccos(cos_t)
    k = np.where(theta < 1e-6, 0.5, 0.5 * theta / np.sin(np.maximum(theta, 1e-12)))
    w = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], -1)
    return k[..., None] * w


def _quat_rotations(quat: Array) -> Array:
    """Rotation matrices (T, 3, 3) of unit quaternions (T, 4) in (x, y, z, w) order (normalised)."""
    x, y, z, w = (quat / np.linalg.norm(quat, axis=1, keepdims=True)).T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        1,
    )


def configuration_rates(model: dyn.Model, q: Array, dt: float) -> tuple[Array, Array]:
    """Central-difference velocities v (T, nv) and accelerations a (T, nv) of a sampled q(t).

    Base: the body twist from g_{k−1}⁻¹ g_{k+1}, ω = log(R_{k−1}ᵀ R_{k+1}) / 2dt and
    v = R_kᵀ (p_{k+1} − p_{k−1}) / 2dt (one-sided at the ends); joints: plain differences.
    """
    T = q.shape[0]
    v = np.zeros((T, model.nv))
    if T < 2:
        return v, np.zeros_like(v)
    lo = np.maximum(np.arange(T) - 1, 0)
    hi = np.minimum(np.arange(T) + 1, T - 1)
    h = ((hi - lo) * dt)[:, None]
    R = _quat_rotations(q[:, 3:7])
    v[:, :3] = np.einsum("kji,kj->ki", R, q[hi, :3] - q[lo, :3]) / h
    v[:, 3:6] = _rotvec(np.einsum("kji,kjl->kil", R[lo], R[hi])) / h
    v[:, 6:] = (q[hi, 7:] - q[lo, 7:]) / h
    a = np.gradient(v, dt, axis=0)
    return v, a


def multibody_zmp(model: dyn.Model, q: Array, v: Array, a: Array, floor_height: float = 0.0) -> Array:
    """ZMP (T, 2) of a whole-body motion: the point of the floor about which the contact wrench that
    the motion needs (RNEA's base wrench, seed paper eq. 16 summed over the links) has no
    horizontal moment."""
    data = model.create_data()
    w = np.stack([dyn.rnea(model, data, q[k], v[k], a[k])[:6].copy() for k in range(q.shape[0])])
    R = _quat_rotations(q[:, 3:7])
    f = np.einsum("kij,kj->ki", R, w[:, :3])
    tau = np.einsum("kij,kj->ki", R, w[:, 3:]) + np.cross(q[:, :3], f)  # about the world origin
    # the moment about (x, y, h) is tau − (x, y, h) × f; its x and y parts vanish at the ZMP
    out = np.empty((q.shape[0], 2))
    out[:, 0] = (floor_height * f[:, 0] - tau[:, 1]) / f[:, 2]
    out[:, 1] = (tau[:, 0] + floor_height * f[:, 1]) / f[:, 2]
    return out


@dataclass(frozen=True)
class ReferenceGait:
    """A walking pattern on the time grid ``t = k dt`` (all arrays have T rows).

    ``q`` (T, nq), ``v`` (T, nv), ``a`` (T, nv): whole-body configuration, velocity and acceleration
    in the simulator's layout; ``com`` (T, 3) and ``zmp`` (T, 2): the COG and ZMP reference; ``cart``:
    the cart-table solution (its own COG and ZMP); ``left``/``right`` (T, 4): sole poses [x, y, z, yaw];
    ``contact`` (T, 2), ``phase`` (T,): the contact schedule; ``ik_residual`` (T, 4): COG, sole
    position, sole rotation, pelvis rotation errors of the IK.
    """

    params: GaitParams
    plan: FootstepPlan
    cart: CartTable
    t: Array
    q: Array
    v: Array
    a: Array
    com: Array
    ik_residual: Array

    @property
    def dt(self) -> float:
        return self.params.dt

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @property
    def zmp(self) -> Array:
        return self.plan.zmp_ref

    @property
    def left(self) -> Array:
        return self.plan.left

    @property
    def right(self) -> Array:
        return self.plan.right

    @property
    def contact(self) -> NDArray:
        return self.plan.contact

    @property
    def phase(self) -> NDArray:
        return self.plan.phase

    @cached_property
    def joint_positions(self) -> Array:
        return self.q[:, 7:]

    @cached_property
    def joint_velocities(self) -> Array:
        return self.v[:, 6:]

    def index(self, time: float) -> int:
        """The sample at (or just before) ``time``, clamped to the pattern."""
        return int(min(max(round(time / self.dt), 0), len(self.t) - 1))

    def support_polygon(self, k: int) -> Array:
        return self.plan.support_polygon(k)

    def __len__(self) -> int:
        return len(self.t)


def generate_reference(
    params: GaitParams | None = None,
    model: dyn.Model | None = None,
    multibody_passes: int = 1,
    *,
    check_reach: bool = True,
) -> ReferenceGait:
    """The full pipeline for one gait (module doc).

    The cart-table COG is exact only for a point mass; the whole robot's ZMP (legs swinging,
    arms) drifts from the reference by ~1–3 cm. With ``multibody_passes`` = n > 0 the ZMP error
    of the whole-body motion, Δp = p_ref − p_multibody, is fed back through the preview
    controller n times (Kajita et al. 2003, §IV, the two-stage preview) and the IK re-solved.
    With ``check_reach`` the solved pattern is checked (:func:`check_reachable`): a gait the legs
    cannot reach raises :class:`GaitConfigError` instead of returning a clamped best effort.
    """
    params = GaitParams.from_yaml() if params is None else params
    return reference_from_plan(plan_footsteps(params), model, multibody_passes, check_reach=check_reach)


def reference_from_plan(
    plan: FootstepPlan,
    model: dyn.Model | None = None,
    multibody_passes: int = 1,
    *,
    check_reach: bool = True,
) -> ReferenceGait:
    """:func:`generate_reference` from a footstep plan (ZMP reference and sole trajectories) already made,
    e.g. one that :func:`plan_footsteps` cannot express (side steps); ``plan.params`` gives the timing,
    ``com_height`` and preview horizon."""
    params = plan.params
    model = dyn.rh1_model() if model is None else model
    controller = PreviewController(params.dt, params.com_height, preview_time=params.preview_time)
    cart = controller.run(plan.zmp_ref)
    T = len(plan.t)
    com = np.zeros((T, 3))
    com[:, :2] = cart.com
    com[:, 2] = params.com_height
    left, right = sole_transforms(plan.left), sole_transforms(plan.right)
    # Pelvis: level, facing the mean heading of the two feet.
    yl, yr = plan.left[:, 3], plan.right[:, 3]
    base_R = _yaw_rotations(np.arctan2(np.sin(yl) + np.sin(yr), np.cos(yl) + np.cos(yr)))
    ik = solve_trajectory(model, com, left, right, base_R)
    v, a = configuration_rates(model, ik.q, params.dt)
    for _ in range(int(multibody_passes)):
        dp = plan.zmp_ref - multibody_zmp(model, ik.q, v, a)
        com[:, :2] += controller.run(dp - dp[0]).com  # starts at rest at 0: a pure correction
        ik = solve_trajectory(model, com, left, right, base_R, q_init=ik.q[0])
        v, a = configuration_rates(model, ik.q, params.dt)
    ref = ReferenceGait(params, plan, cart, plan.t.copy(), ik.q, v, a, com, ik.residual)
    if check_reach:
        check_reachable(ref, model)
    return ref


#: IK residual tolerances of :func:`check_reachable`: COG (m), sole position (m), sole rotation (rad), pelvis (rad).
REACH_TOLERANCE = (1e-3, 1e-3, 1e-3, 1e-3)
#: A leg joint within this of its URDF limit sits on the IK's clamp (which keeps 1e-3 rad inside).
CLAMP_TOLERANCE = 2e-3
_RESIDUALS = ("COG position", "sole position", "sole rotation", "pelvis rotation")


def _leg_joints(model: dyn.Model) -> NDArray:
    return np.array([("hip" in n or "knee" in n or "ankle" in n) for n in model.joint_names])


def reach_report(ref: ReferenceGait, model: dyn.Model) -> str | None:
    """Why the legs do not reach ``ref`` (the first offending sample, residual, joint), or None if they do.

    Unreachable: an IK residual above :data:`REACH_TOLERANCE`, or a leg joint (hip, knee, ankle) on
    the IK's clamp (within :data:`CLAMP_TOLERANCE` of its URDF limit): there the IK returned its best
    effort, not the pattern asked for.
    """
    tol = np.asarray(REACH_TOLERANCE)
    bad_res = ref.ik_residual > tol
    leg = _leg_joints(model)
    qj = ref.joint_positions
    lo = qj[:, leg] - model.q_lower[leg] <= CLAMP_TOLERANCE
    hi = model.q_upper[leg] - qj[:, leg] <= CLAMP_TOLERANCE
    bad_k = np.flatnonzero(bad_res.any(axis=1) | lo.any(axis=1) | hi.any(axis=1))
    if bad_k.size == 0:
        return None
    k = int(bad_k[0])
    names = np.asarray(model.joint_names)[leg]
    parts = [
        f"{_RESIDUALS[i]} residual {ref.ik_residual[k, i] * 1e3:.3g} {'mm' if i < 2 else 'mrad'} "
        f"(tolerance {tol[i] * 1e3:g})"
        for i in np.flatnonzero(bad_res[k])
    ]
    clamped = [(n, "lower") for n in names[lo[k]]] + [(n, "upper") for n in names[hi[k]]]
    parts += [f"{n} on its {side} limit" for n, side in clamped]
    plan, p = ref.plan, ref.params
    phase = ("double support", "left stance", "right stance")[int(plan.phase[k])]
    where = f"at t = {ref.t[k]:.3f} s (sample {k}, step {int(plan.step_index[k])}, {phase}; {bad_k.size} samples)"
    return f"{_suspect(p, plan, k, clamped)}: the IK misses its targets {where}: {', '.join(parts)}"


def _suspect(p: GaitParams, plan: FootstepPlan, k: int, clamped: list[tuple[str, str]]) -> str:
    """The gait field most likely responsible, with the limit that bounds it (the limits were measured
    at the default com_height and step_width; a change of either is suspected first where it fits)."""
    measured = GaitParams()
    joints = " ".join(n for n, _ in clamped)
    standing = int(plan.step_index[k]) == 0
    if standing and p.com_height != measured.com_height:
        low = p.com_height < measured.com_height
        return (
            f"gait.com_height = {p.com_height:g} m is {'below' if low else 'beyond'} what the legs reach standing "
            f"(thigh + shank 0.60 m; the limits were measured at com_height {measured.com_height:g} m)"
        )
    if standing or "roll" in joints:
        return (
            f"gait.step_width = {p.step_width:g} m is beyond what the legs reach at com_height {p.com_height:g} m "
            f"(there is no max_step_width; {measured.step_width:g} m is reached)"
        )
    if "yaw" in joints:
        return (
            f"gait.turn_per_step = {p.turn_per_step:g} rad is beyond what the legs reach; "
            f"gait.max_turn_per_step = {p.max_turn_per_step:g} rad"
        )
    if p.com_height != measured.com_height:
        return (
            f"gait.com_height = {p.com_height:g} m: the legs do not reach gait.step_length = {p.step_length:g} m "
            f"there (gait.max_step_length = {p.max_step_length:g} m holds at com_height {measured.com_height:g} m)"
        )
    return (
        f"gait.step_length = {p.step_length:g} m is beyond what the legs reach; "
        f"gait.max_step_length = {p.max_step_length:g} m"
    )


def check_reachable(ref: ReferenceGait, model: dyn.Model) -> None:
    """Raise :class:`GaitConfigError` if the legs do not reach ``ref`` (:func:`reach_report`): a gait the
    legs cannot reach must never become a silently clamped reference."""
    report = reach_report(ref, model)
    if report is not None:
        raise GaitConfigError(report)


__all__ = [
    "ReferenceGait",
    "check_reachable",
    "configuration_rates",
    "generate_reference",
    "reach_report",
    "reference_from_plan",
    "sole_transforms",
]
