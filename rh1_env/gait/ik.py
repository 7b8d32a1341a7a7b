"""Whole-body inverse kinematics on the POE Jacobians: COG, both soles, pelvis attitude.

Damped least squares (Nakamura & Hanafusa 1986; Wampler 1986) over the tangent space of
q, with the twist Jacobians of the seed paper's eq. 4 (``dynamics.kinematics``). Each
iteration solves

    (Σ_t w_t J_tᵀ J_t + W_post + λ 1) Δv = Σ_t w_t J_tᵀ e_t + W_post (q_nom − q)

for the tasks t: the whole-body COG (3 rows, world), each sole frame (6 rows: world
position and world rotation error log(R* Rᵀ)), the pelvis attitude (3 rows); W_post a
small posture pull toward a nominal pose (the arms hang, the waist faces forward), then
q ← q ⊕ Δv with joint angles clamped inside the URDF limits. A whole trajectory is
solved in one compiled call, each sample warm-started from the previous one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

import dynamics as dyn
from dynamics.integrators import integrate_into
from dynamics.kinematics import com_kernel, frame_jacobian_world_aligned, jcom_kernel, poe_kernel

Array = NDArray[np.float64]


@njit(cache=True)
def _cholesky_solve(H: np.ndarray, g: np.ndarray, L: np.ndarray, x: np.ndarray) -> bool:
    """Solve H x = g for a symmetric positive-definite H (n × n) by Cholesky, no allocation."""
    n = H.shape[0]
    for r in range(n):
        for c in range(r + 1):
            acc = H[r, c]
            for k in range(c):
                acc -= L[r, k] * L[c, k]
            if r == c:
                if not acc > 0.0:
                    return False
                L[r, r] = math.sqrt(acc)
            else:
                L[r, c] = acc / L[c, c]
    for r in range(n):
        acc = g[r]
        for k in range(r):
            acc -= L[r, k] * x[k]
        x[r] = acc / L[r, r]
    for r in range(n - 1, -1, -1):
        acc = x[r]
        for k in range(r + 1, n):
            acc -= L[k, r] * x[k]
        x[r] = acc / L[r, r]
    return True


@njit(cache=True)
def _rotation_error(Rt: np.ndarray, R: np.ndarray, out: np.ndarray, o: int) -> float:
    """out[o:o+3] = log(R_t Rᵀ) (world frame, MLS eq. 2.17); returns its norm."""
    # E = R_t Rᵀ, entry (r, c) = row r of R_t · row c of R
    e00 = Rt[0, 0] * R[0, 0] + Rt[0, 1] * R[0, 1] + Rt[0, 2] * R[0, 2]
    e11 = Rt[1, 0] * R[1, 0] + Rt[1, 1] * R[1, 1] + Rt[1, 2] * R[1, 2]
    e22 = Rt[2, 0] * R[2, 0] + Rt[2, 1] * R[2, 1] + Rt[2, 2] * R[2, 2]
    e01 = Rt[0, 0] * R[1, 0] + Rt[0, 1] * R[1, 1] + Rt[0, 2] * R[1, 2]
    e10 = Rt[1, 0] * R[0, 0] + Rt[1, 1] * R[0, 1] + Rt[1, 2] * R[0, 2]
    e02 = Rt[0, 0] * R[2, 0] + Rt[0, 1] * R[2, 1] + Rt[0, 2] * R[2, 2]
    e20 = Rt[2, 0] * R[0, 0] + Rt[2, 1] * R[0, 1] + Rt[2, 2] * R[0, 2]
    e12 = Rt[1, 0] * R[2, 0] + Rt[1, 1] * R[2, 1] + Rt[1, 2] * R[2, 2]
    e21 = Rt[2, 0] * R[1, 0] + Rt[2, 1] * R[1, 1] + Rt[2, 2] * R[1, 2]
    cos_t = min(1.0, max(-1.0, 0.5 * (e00 + e11 + e22 - 1.0)))
    theta = math.acos(cos_t)
    k = 0.5 if theta < 1e-6 else 0.5 * theta / math.sin(theta)
    out[o] = k * (e21 - e12)
    out[o + 1] = k * (e02 - e20)
    out[o + 2] = k * (e10 - e01)
    return theta


@njit(cache=True)
def _add_task(J: np.ndarray, rows: int, e: np.ndarray, w: float, H: np.ndarray, g: np.ndarray) -> None:
    """H += w Jᵀ J, g += w Jᵀ e over the first ``rows`` rows of J."""
    nv = H.shape[0]
    for a in range(nv):
        ga = 0.0
        for r in range(rows):
            ga += J[r, a] * e[r]
        g[a] += w * ga
        for b in range(a, nv):
            acc = 0.0
            for r in range(rows):
                acc += J[r, a] * J[r, b]
            H[a, b] += w * acc
            if b != a:
                H[b, a] += w * acc


@njit(cache=True)
def ik_trajectory_kernel(
    topology,
    body_kin,
    twist_home,
    home_pose,
    frame_parent,
    frame_placement,
    fid_l,
    fid_r,
    com_t,
    left_t,
    right_t,
    base_R_t,
    q_nom,
    weights,
    w_post,
    damping,
    q_lo,
    q_hi,
    n_iter,
    n_iter_first,
    q0,
    poe,
    oMi,
    joint_twists,
    oMf,
    exp_work,
    subtree,
    com,
    Jcom,
    J6,
    H,
    g,
    L,
    dv,
    e,
    qtmp,
    out_q,
    out_err,
):
    """Solve every sample k of the targets (COG, soles, pelvis attitude); see the module doc.

    out_err[k] = (|COG error|, max sole position error, max sole rotation error, pelvis
    rotation error) after the last iteration of sample k.
    """
    nq = q0.shape[0]
    nv = nq - 1
    q = qtmp[0]
    for i in range(nq):
        q[i] = q0[i]
    for k in range(com_t.shape[0]):
        iters = n_iter_first if k == 0 else n_iter
        for it in range(iters + 1):
            poe_kernel(
                topology, twist_home, home_pose, frame_parent, frame_placement, q, poe, oMi, joint_twists, oMf, exp_work
            )
            com_kernel(topology, body_kin, oMi, subtree, com)
            for r in range(nv):
                g[r] = 0.0
                for c in range(nv):
                    H[r, c] = 0.0
            # COG
            ec = 0.0
            for r in range(3):
                e[r] = com_t[k, r] - com[r]
                ec += e[r] * e[r]
            err_c = math.sqrt(ec)
            # soles
            err_p = 0.0
            err_r = 0.0
            for side in range(2):
                fid = fid_l if side == 0 else fid_r
                T = left_t[k] if side == 0 else right_t[k]
                ep = 0.0
                for r in range(3):
                    e[3 + 6 * side + r] = T[r, 3] - oMf[fid, r, 3]
                    ep += e[3 + 6 * side + r] ** 2
                err_p = max(err_p, math.sqrt(ep))
                err_r = max(err_r, _rotation_error(T, oMf[fid], e, 6 + 6 * side))
            err_b = _rotation_error(base_R_t[k], oMi[0], e, 15)
            out_err[k, 0] = err_c
            out_err[k, 1] = err_p
            out_err[k, 2] = err_r
            out_err[k, 3] = err_b
            if it == iters:
                break
            jcom_kernel(topology, oMi, joint_twists, subtree, Jcom)
            _add_task(Jcom, 3, e[0:3], weights[0], H, g)
            for side in range(2):
                fid = fid_l if side == 0 else fid_r
                frame_jacobian_world_aligned(topology, frame_parent, oMf, oMi, joint_twists, fid, J6)
                # position rows (weights[1]) then rotation rows (weights[2])
                for r in range(3):
                    for c in range(nv):
                        J6[r, c] *= math.sqrt(weights[1])
                        J6[3 + r, c] *= math.sqrt(weights[2])
                    e[3 + 6 * side + r] *= math.sqrt(weights[1])
                    e[6 + 6 * side + r] *= math.sqrt(weights[2])
                _add_task(J6, 6, e[3 + 6 * side : 9 + 6 * side], 1.0, H, g)
            # pelvis attitude: world angular velocity = R_b ω_b → rows [0 | R_b | 0]
            for r in range(3):
                for c in range(nv):
                    J6[r, c] = 0.0
                for c in range(3):
                    J6[r, 3 + c] = oMi[0, r, c]
            _add_task(J6, 3, e[15:18], weights[3], H, g)
            for j in range(nv):
                H[j, j] += damping
            for j in range(nv - 6):
                H[6 + j, 6 + j] += w_post[j]
                g[6 + j] += w_post[j] * (q_nom[7 + j] - q[7 + j])
            if not _cholesky_solve(H, g, L, dv):
                break
            integrate_into(q, dv, 1.0, qtmp[1])
            for i in range(nq):
                q[i] = qtmp[1, i]
            for j in range(nq - 7):
                q[7 + j] = min(q_hi[j], max(q_lo[j], q[7 + j]))
        for i in range(nq):
            out_q[k, i] = q[i]


@dataclass(frozen=True)
class IKResult:
    """Solved configurations (T, nq) and the residuals (T, 4): COG (m), sole position (m),
    sole rotation (rad), pelvis rotation (rad)."""

    q: Array
    residual: Array


def crouched_configuration(model: dyn.Model, bend: float = 0.4) -> Array:
    """A flat-footed crouch to start the IK away from the straight-knee singularity:
    hip pitch −a, knee +2a, ankle pitch −a (``docs/model.md`` sign conventions)."""
    q = model.neutral_configuration()
    for side in "lr":
        q[7 + model.joint_id(f"{side}_hip_pitch")] = -bend
        q[7 + model.joint_id(f"{side}_knee_pitch")] = 2 * bend
        q[7 + model.joint_id(f"{side}_ankle_pitch")] = -bend
    return q


def solve_trajectory(
    model: dyn.Model,
    com: Array,
    left: Array,
    right: Array,
    base_rotation: Array,
    q_init: Array | None = None,
    q_nominal: Array | None = None,
    n_iter: int = 4,
    n_iter_first: int = 60,
    weights: tuple[float, float, float, float] = (10.0, 1.0, 0.1, 0.1),
    posture_weight: float = 1e-6,
    arm_posture_weight: float = 1e-4,
    damping: float = 1e-9,
    limit_margin: float = 1e-3,
    left_frame: str = "l_sole",
    right_frame: str = "r_sole",
) -> IKResult:
    """Whole-body IK for T samples of targets: COG (T, 3) world; soles (T, 4, 4) world poses;
    pelvis rotation (T, 3, 3). Returns the configurations and the residuals."""
    com = np.ascontiguousarray(com, dtype=float)
    left = np.ascontiguousarray(left, dtype=float)
    right = np.ascontiguousarray(right, dtype=float)
    base_rotation = np.ascontiguousarray(base_rotation, dtype=float)
    T = com.shape[0]
    for name, a, shape in (
        ("com", com, (T, 3)),
        ("left", left, (T, 4, 4)),
        ("right", right, (T, 4, 4)),
        ("base_rotation", base_rotation, (T, 3, 3)),
    ):
        if a.shape != shape:
            raise ValueError(f"{name} must have shape {shape}, got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} contains NaN or inf")
    q0 = crouched_configuration(model) if q_init is None else np.ascontiguousarray(q_init, dtype=float)
    q_nom = crouched_configuration(model) if q_nominal is None else np.ascontiguousarray(q_nominal, dtype=float)
    w_post = np.full(model.njoints, posture_weight)
    for k, name in enumerate(model.joint_names):
        if "shoulder" in name or "elbow" in name or "wrist" in name or name == "waist_yaw":
            w_post[k] = arm_posture_weight
    data = model.create_data()
    out_q = np.zeros((T, model.nq))
    out_err = np.zeros((T, 4))
    ik_trajectory_kernel(
        model.topology,
        model.body_kin,
        model.twist_home,
        model.home_pose,
        model.frame_parent,
        model.frame_placement,
        model.frame_id(left_frame),
        model.frame_id(right_frame),
        com,
        left,
        right,
        base_rotation,
        q_nom,
        np.array(weights, dtype=float),
        w_post,
        float(damping),
        model.q_lower + limit_margin,
        model.q_upper - limit_margin,
        int(n_iter),
        int(n_iter_first),
        q0,
        data.poe,
        data.oMi,
        data.joint_twists,
        data.oMf,
        data.exp_work,
        data.subtree,
        data.com,
        data.Jcom,
        np.zeros((6, model.nv)),
        np.zeros((model.nv, model.nv)),
        np.zeros(model.nv),
        np.zeros((model.nv, model.nv)),
        np.zeros(model.nv),
        np.zeros(18),
        np.zeros((2, model.nq)),
        out_q,
        out_err,
    )
    return IKResult(out_q, out_err)
