"""Forward kinematics by the product of exponentials, Jacobians from twists, COG.

* :func:`forward_kinematics` — every body frame in the world by the POE formula
  ``g_i(q) = g_b e^{ξ̂_1 θ_1} ⋯ e^{ξ̂_i θ_i} g_i(0)`` over the joints on the path
  from the root to body i (seed paper eq. 8; MLS eq. 3.3), where ``g_b`` is the
  free-floating base pose and ξ_j are the joint twists at home in the root frame.
* :func:`spatial_jacobian`, :func:`body_jacobian` — from the current joint twists
  ``ξ'_j = Ad_{g_b e^{ξ̂_1θ_1}⋯e^{ξ̂_{j−1}θ_{j−1}}} ξ_j`` with no differentiation
  (paper eq. 4; MLS eqs. 3.54 and 3.56).
* :func:`center_of_mass`, :func:`jacobian_center_of_mass` — whole-body COG
  ``Σ m_i c_i / Σ m_i`` and its Jacobian.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from . import lie
from ._spatial import STATUS_BAD_Q, STATUS_OK, all_finite, quat_to_rot
from .model import TOPO_IQ, TOPO_IV, TOPO_PARENT, Data, Model

Array = NDArray[np.float64]


def check_vector(x: object, n: int, name: str) -> Array:
    """``x`` as a contiguous float64 vector of length n, or a ValueError naming ``name``."""
    a = np.ascontiguousarray(x, dtype=np.float64)
    if a.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got {a.shape}")
    return a


def raise_status(status: int, names: tuple[str, ...]) -> None:
    """Turn a kernel's status code (1 = first argument non-finite, …) into a ValueError."""
    if status != STATUS_OK:
        raise ValueError(f"{names[status - 1]} contains NaN or inf")


@njit(cache=True)
def _exp_twist_into(xi: np.ndarray, theta: float, out: np.ndarray) -> None:
    """out = e^{ξ̂ θ} for a joint twist ξ = (v, ω), ‖ω‖ ∈ {0, 1} (MLS eq. 2.36).

    Revolute (‖ω‖ = 1): R = e^{ω̂θ}, p = (1 − R)(ω × v) + ω ωᵀ v θ.
    Prismatic (ω = 0): R = 1, p = v θ.
    """
    vx, vy, vz = xi[0], xi[1], xi[2]
    wx, wy, wz = xi[3], xi[4], xi[5]
    for r in range(4):
        for c in range(4):
            out[r, c] = 1.0 if r == c else 0.0
    if wx * wx + wy * wy + wz * wz < 0.5:
        out[0, 3] = vx * theta
        out[1, 3] = vy * theta
        out[2, 3] = vz * theta
        return
    s = math.sin(theta)
    c1 = 1.0 - math.cos(theta)
    out[0, 0] = 1.0 + c1 * (wx * wx - 1.0)
    out[1, 1] = 1.0 + c1 * (wy * wy - 1.0)
    out[2, 2] = 1.0 + c1 * (wz * wz - 1.0)
    out[0, 1] = c1 * wx * wy - s * wz
    out[1, 0] = c1 * wx * wy + s * wz
    out[0, 2] = c1 * wx * wz + s * wy
    out[2, 0] = c1 * wx * wz - s * wy
    out[1, 2] = c1 * wy * wz - s * wx
    out[2, 1] = c1 * wy * wz + s * wx
    ux = wy * vz - wz * vy
    uy = wz * vx - wx * vz
    uz = wx * vy - wy * vx
    wv = (wx * vx + wy * vy + wz * vz) * theta
    w = (wx, wy, wz)
    u = (ux, uy, uz)
    for r in range(3):
        acc = u[r] - (out[r, 0] * ux + out[r, 1] * uy + out[r, 2] * uz)
        out[r, 3] = acc + w[r] * wv


@njit(cache=True)
def _mul44_into(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """out = a b for homogeneous transforms (out must not alias a or b)."""
    for r in range(3):
        for c in range(4):
            acc = a[r, 0] * b[0, c] + a[r, 1] * b[1, c] + a[r, 2] * b[2, c]
            if c == 3:
                acc += a[r, 3]
            out[r, c] = acc
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 1.0


@njit(cache=True)
def _adjoint_apply(g: np.ndarray, xi: np.ndarray, out: np.ndarray) -> None:
    """out = Ad_g ξ = (R v + p × R ω, R ω) (MLS eq. 2.58)."""
    w0 = g[0, 0] * xi[3] + g[0, 1] * xi[4] + g[0, 2] * xi[5]
    w1 = g[1, 0] * xi[3] + g[1, 1] * xi[4] + g[1, 2] * xi[5]
    w2 = g[2, 0] * xi[3] + g[2, 1] * xi[4] + g[2, 2] * xi[5]
    px, py, pz = g[0, 3], g[1, 3], g[2, 3]
    for r in range(3):
        out[r] = g[r, 0] * xi[0] + g[r, 1] * xi[1] + g[r, 2] * xi[2]
    out[0] += py * w2 - pz * w1
    out[1] += pz * w0 - px * w2
    out[2] += px * w1 - py * w0
    out[3] = w0
    out[4] = w1
    out[5] = w2


@njit(cache=True)
def poe_kernel(topology, twist_home, home_pose, frame_parent, frame_placement, q, poe, oMi,
                joint_twists, oMf, exp_work):
    """Paper eq. 8 for every body, then every frame: oMf = oMi[body] · placement."""
    if not all_finite(q):
        return STATUS_BAD_Q
    base = poe[0]
    rot = quat_to_rot(q)
    for r in range(3):
        for c in range(3):
            base[r, c] = rot[3 * r + c]
        base[r, 3] = q[r]
        base[3, r] = 0.0
    base[3, 3] = 1.0
    _mul44_into(base, home_pose[0], oMi[0])
    for k in range(6):
        joint_twists[0, k] = 0.0
    nb = topology.shape[0]
    for i in range(1, nb):
        lam = topology[i, TOPO_PARENT]
        _adjoint_apply(poe[lam], twist_home[i], joint_twists[i])
        _exp_twist_into(twist_home[i], q[topology[i, TOPO_IQ]], exp_work)
        _mul44_into(poe[lam], exp_work, poe[i])
        _mul44_into(poe[i], home_pose[i], oMi[i])
    for f in range(frame_parent.shape[0]):
        _mul44_into(oMi[frame_parent[f]], frame_placement[f], oMf[f])
    return STATUS_OK


def forward_kinematics(model: Model, data: Data, q: Array) -> Array:
    """Pose of every body (``data.oMi``, nb×4×4) and frame (``data.oMf``) in the world.

    Product of exponentials, seed paper eq. 8 (MLS eq. 3.3) with the floating base
    ``g_b = (R(quat), p)`` in front. Also stores the current joint twists ξ'_i
    (world frame) in ``data.joint_twists`` for the Jacobians (paper eq. 4).
    Returns ``data.oMi``.
    """
    q = check_vector(q, model.nq, "q")
    status = poe_kernel(model.topology, model.twist_home, model.home_pose, model.frame_parent,
                         model.frame_placement, q, data.poe, data.oMi, data.joint_twists,
                         data.oMf, data.exp_work)
    raise_status(status, ("q",))
    return data.oMi


def frame_pose(model: Model, data: Data, q: Array, frame: str | int) -> Array:
    """World pose (4×4) of a frame, by name or index (a copy)."""
    fid = model.frame_id(frame) if isinstance(frame, str) else int(frame)
    forward_kinematics(model, data, q)
    return data.oMf[fid].copy()


def _ancestors(model: Model, body: int) -> list[int]:
    """Bodies on the path root → body, excluding the root."""
    path = []
    parent = model.parent
    while body > 0:
        path.append(body)
        body = int(parent[body])
    return path[::-1]


def spatial_jacobian(model: Model, data: Data, q: Array, frame: str | int) -> Array:
    """Spatial Jacobian J^s (6 × nv) of a frame: its spatial twist is V^s = J^s v.

    Columns (paper eq. 4, MLS eq. 3.54): the base body twist enters through
    ``Ad_{g_b}``; joint j contributes its current twist ξ'_j when it lies on the
    path to the frame's body, else zero. Spatial velocity in MLS's sense:
    ``V^s = (ġ g⁻¹)^∨``, i.e. (−ω × p + ṗ, ω) in world coordinates.
    """
    fid = model.frame_id(frame) if isinstance(frame, str) else int(frame)
    forward_kinematics(model, data, q)
    J = np.zeros((6, model.nv))
    J[:, :6] = lie.adjoint(data.poe[0])
    iv = model.topology[:, TOPO_IV]
    for b in _ancestors(model, int(model.frame_parent[fid])):
        J[:, iv[b]] = data.joint_twists[b]
    return J


def body_jacobian(model: Model, data: Data, q: Array, frame: str | int) -> Array:
    """Body Jacobian J^b = Ad_{g⁻¹} J^s (6 × nv) of a frame (MLS eq. 3.56, paper eq. 4).

    Its body twist (velocity of the frame origin and angular velocity, both in the
    frame's own axes) is ``V^b = J^b v`` — Pinocchio's ``LOCAL`` frame Jacobian.
    """
    fid = model.frame_id(frame) if isinstance(frame, str) else int(frame)
    Js = spatial_jacobian(model, data, q, fid)
    return lie.adjoint(lie.inverse(data.oMf[fid])) @ Js


@njit(cache=True)
def com_kernel(topology, body_kin, oMi, subtree, com):
    """Subtree masses and mass-weighted world COGs (backward pass), whole-body COG."""
    nb = topology.shape[0]
    for i in range(nb):
        m = body_kin[i, 18]
        subtree[i, 0] = m
        for r in range(3):
            c = oMi[i, r, 3]
            for k in range(3):
                c += oMi[i, r, k] * body_kin[i, 19 + k] / m if m > 0.0 else 0.0
            subtree[i, 1 + r] = m * c
    for i in range(nb - 1, 0, -1):
        lam = topology[i, TOPO_PARENT]
        for k in range(4):
            subtree[lam, k] += subtree[i, k]
    for r in range(3):
        com[r] = subtree[0, 1 + r] / subtree[0, 0]


@njit(cache=True)
def jcom_kernel(topology, oMi, joint_twists, subtree, Jcom):
    """COG Jacobian: column j = (m_sub v'_j + ω'_j × (m c)_sub) / M for ξ'_j = (v'_j, ω'_j)."""
    nb = topology.shape[0]
    M = subtree[0, 0]
    cx, cy, cz = subtree[0, 1] / M, subtree[0, 2] / M, subtree[0, 3] / M
    px, py, pz = oMi[0, 0, 3], oMi[0, 1, 3], oMi[0, 2, 3]
    for k in range(3):
        # Base linear velocity (base frame) moves every point by R e_k.
        for r in range(3):
            Jcom[r, k] = oMi[0, r, k]
        # Base angular velocity ω = R e_k moves the COG by ω × (c − p).
        wx, wy, wz = oMi[0, 0, k], oMi[0, 1, k], oMi[0, 2, k]
        Jcom[0, 3 + k] = wy * (cz - pz) - wz * (cy - py)
        Jcom[1, 3 + k] = wz * (cx - px) - wx * (cz - pz)
        Jcom[2, 3 + k] = wx * (cy - py) - wy * (cx - px)
    for i in range(1, nb):
        j = topology[i, TOPO_IV]
        m = subtree[i, 0]
        vx, vy, vz = joint_twists[i, 0], joint_twists[i, 1], joint_twists[i, 2]
        wx, wy, wz = joint_twists[i, 3], joint_twists[i, 4], joint_twists[i, 5]
        hx, hy, hz = subtree[i, 1], subtree[i, 2], subtree[i, 3]
        Jcom[0, j] = (m * vx + wy * hz - wz * hy) / M
        Jcom[1, j] = (m * vy + wz * hx - wx * hz) / M
        Jcom[2, j] = (m * vz + wx * hy - wy * hx) / M


def center_of_mass(model: Model, data: Data, q: Array) -> Array:
    """Whole-body COG in the world, ``Σ m_i c_i / Σ m_i`` (``data.com``, 3)."""
    forward_kinematics(model, data, q)
    com_kernel(model.topology, model.body_kin, data.oMi, data.subtree, data.com)
    return data.com


def jacobian_center_of_mass(model: Model, data: Data, q: Array) -> Array:
    """COG Jacobian (``data.Jcom``, 3 × nv): ċ = Jcom v. Also updates ``data.com``."""
    center_of_mass(model, data, q)
    jcom_kernel(model.topology, data.oMi, data.joint_twists, data.subtree, data.Jcom)
    return data.Jcom


@njit(cache=True)
def frame_jacobian_world_aligned(topology, frame_parent, oMf, oMi, joint_twists, fid, J):
    """J (6 × nv) of frame ``fid`` in world-aligned axes at the frame origin (Pinocchio's
    ``LOCAL_WORLD_ALIGNED``): rows 0–2 the world velocity of the origin p, rows 3–5 the world
    angular velocity. From the current twists ξ'_j = (v'_j, ω'_j) (paper eq. 4): column j is
    (v'_j + ω'_j × p, ω'_j) for the joints on the path, zero elsewhere. Needs
    ``forward_kinematics`` (or its kernel) first.
    """
    nv = J.shape[1]
    for r in range(6):
        for c in range(nv):
            J[r, c] = 0.0
    px, py, pz = oMf[fid, 0, 3], oMf[fid, 1, 3], oMf[fid, 2, 3]
    bx, by, bz = oMi[0, 0, 3], oMi[0, 1, 3], oMi[0, 2, 3]
    dx, dy, dz = px - bx, py - by, pz - bz
    for k in range(3):
        ex, ey, ez = oMi[0, 0, k], oMi[0, 1, k], oMi[0, 2, k]
        J[0, k] = ex
        J[1, k] = ey
        J[2, k] = ez
        # base angular velocity R e_k moves p by (R e_k) × (p − p_b)
        J[0, 3 + k] = ey * dz - ez * dy
        J[1, 3 + k] = ez * dx - ex * dz
        J[2, 3 + k] = ex * dy - ey * dx
        J[3, 3 + k] = ex
        J[4, 3 + k] = ey
        J[5, 3 + k] = ez
    b = frame_parent[fid]
    while b > 0:
        j = topology[b, TOPO_IV]
        vx, vy, vz = joint_twists[b, 0], joint_twists[b, 1], joint_twists[b, 2]
        wx, wy, wz = joint_twists[b, 3], joint_twists[b, 4], joint_twists[b, 5]
        J[0, j] = vx + wy * pz - wz * py
        J[1, j] = vy + wz * px - wx * pz
        J[2, j] = vz + wx * py - wy * px
        J[3, j] = wx
        J[4, j] = wy
        J[5, j] = wz
        b = topology[b, TOPO_PARENT]


def frame_jacobian(model: Model, data: Data, q: Array, frame: str | int) -> Array:
    """Frame Jacobian in world-aligned axes at the frame origin (6 × nv, ``data.J``):
    ``[ṗ; ω] = J v`` with ṗ the world velocity of the frame origin and ω its world angular
    velocity (Pinocchio's ``LOCAL_WORLD_ALIGNED``)."""
    fid = model.frame_id(frame) if isinstance(frame, str) else int(frame)
    forward_kinematics(model, data, q)
    frame_jacobian_world_aligned(model.topology, model.frame_parent, data.oMf, data.oMi, data.joint_twists, fid,
                                 data.J)
    return data.J
