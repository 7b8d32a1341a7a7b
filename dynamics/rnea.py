"""Recursive Newton–Euler inverse dynamics on the Lie group SE(3).

Park, Bobrow & Ploen, "A Lie group formulation of robot dynamics", IJRR 14(6),
1995 (the seed paper's ref. [7]), their Table 1, extended to a free-floating base:

forward, i = 1 … n (λ = parent of i, T_{λ,i} = X_i e^{[A_i] θ_i}):
    V_i = Ad_{T_{λ,i}⁻¹} V_λ + A_i θ̇_i
    V̇_i = Ad_{T_{λ,i}⁻¹} V̇_λ + ad_{V_i} A_i θ̇_i + A_i θ̈_i
    F_i = G_i V̇_i − ad_{V_i}ᵀ G_i V_i
backward, i = n … 1:
    τ_i = A_iᵀ F_i,   F_λ += Ad_{T_{λ,i}⁻¹}ᵀ F_i

The base (body 0) has V_0 = v[0:6] and V̇_0 = a[0:6] − (R_bᵀ g, 0): gravity enters
as an upward acceleration of the base (Featherstone's trick), so that the
base row of τ is the wrench (in the base frame) the floating base would need.
``−ad_Vᵀ G V = (ω × P, v × P + ω × L)`` is the gyroscopic term of seed paper
eq. 16; it carries the Coriolis and centrifugal torques that paper eq. 10 omits.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ._spatial import (
    FASTMATH,
    STATUS_BAD_A,
    STATUS_BAD_Q,
    STATUS_BAD_V,
    STATUS_OK,
    W_A,
    W_F,
    W_P,
    W_R,
    W_V,
    all_finite,
    body_inertia_times,
    child_velocity,
    force_to_parent_add,
    joint_transform,
    motion_to_child,
    quat_to_rot_into,
)
from .kinematics import check_vector, raise_status
from .model import KIN_AXIS, TOPO_IV, TOPO_PARENT, Data, Model

Array = NDArray[np.float64]


@njit(cache=True, fastmath=FASTMATH)
def base_transform(q: np.ndarray, work: np.ndarray) -> None:
    """Row 0 of the body work: the base pose (R(quat), p) in the world."""
    quat_to_rot_into(q, work[0], W_R)
    for r in range(3):
        work[0, W_P + r] = q[r]


@njit(cache=True, fastmath=FASTMATH)
def gyroscopic_force(body_kin: np.ndarray, i: int, work: np.ndarray, out: np.ndarray, o: int) -> None:
    """out[o:o+6] = −ad_{V_i}ᵀ G_i V_i = (ω × P, v × P + ω × L), (P, L) = G_i V_i (seed paper eq. 16)."""
    row = work[i]
    body_inertia_times(body_kin, i, row, W_V, out, o)
    Px, Py, Pz = out[o], out[o + 1], out[o + 2]
    Lx, Ly, Lz = out[o + 3], out[o + 4], out[o + 5]
    vx, vy, vz = row[W_V], row[W_V + 1], row[W_V + 2]
    wx, wy, wz = row[W_V + 3], row[W_V + 4], row[W_V + 5]
    out[o] = wy * Pz - wz * Py
    out[o + 1] = wz * Px - wx * Pz
    out[o + 2] = wx * Py - wy * Px
    out[o + 3] = vy * Pz - vz * Py + wy * Lz - wz * Ly
    out[o + 4] = vz * Px - vx * Pz + wz * Lx - wx * Lz
    out[o + 5] = vx * Py - vy * Px + wx * Ly - wy * Lx


@njit(cache=True, fastmath=FASTMATH)
def body_force(body_kin: np.ndarray, i: int, work: np.ndarray) -> None:
    """F_i = G_i V̇_i − ad_{V_i}ᵀ G_i V_i (Park–Bobrow–Ploen eq. 25; seed paper eq. 16)."""
    row = work[i]
    body_inertia_times(body_kin, i, row, W_V, row, W_F)  # momentum (P, L) = G V
    Px, Py, Pz = row[W_F], row[W_F + 1], row[W_F + 2]
    Lx, Ly, Lz = row[W_F + 3], row[W_F + 4], row[W_F + 5]
    vx, vy, vz = row[W_V], row[W_V + 1], row[W_V + 2]
    wx, wy, wz = row[W_V + 3], row[W_V + 4], row[W_V + 5]
    g0 = wy * Pz - wz * Py
    g1 = wz * Px - wx * Pz
    g2 = wx * Py - wy * Px
    g3 = vy * Pz - vz * Py + wy * Lz - wz * Ly
    g4 = vz * Px - vx * Pz + wz * Lx - wx * Lz
    g5 = vx * Py - vy * Px + wx * Ly - wy * Lx
    body_inertia_times(body_kin, i, row, W_A, row, W_F)
    row[W_F] += g0
    row[W_F + 1] += g1
    row[W_F + 2] += g2
    row[W_F + 3] += g3
    row[W_F + 4] += g4
    row[W_F + 5] += g5


@njit(cache=True, fastmath=FASTMATH)
def forward_velocity_pass(topology: np.ndarray, body_kin: np.ndarray, gravity: np.ndarray,
                          q: np.ndarray, v: np.ndarray, a: np.ndarray, work: np.ndarray) -> None:
    """The forward half of RNEA: T_{λ,i}, V_i, V̇_i and F_i for every body."""
    base_transform(q, work)
    row = work[0]
    for k in range(6):
        row[W_V + k] = v[k]
        row[W_A + k] = a[k]
    # V̇_0 −= (Rᵀ g, 0)
    for c in range(3):
        row[W_A + c] -= row[c] * gravity[0] + row[3 + c] * gravity[1] + row[6 + c] * gravity[2]
    body_force(body_kin, 0, work)
    nb = topology.shape[0]
    for i in range(1, nb):
        joint_transform(topology, body_kin, q, i, work)
        row = work[i]
        c = child_velocity(topology, body_kin, v, i, work)
        motion_to_child(work, i, work[topology[i, TOPO_PARENT]], W_A, row, W_A)
        qdd = a[topology[i, TOPO_IV]]
        for k in range(6):
            row[W_A + k] += c[k] + body_kin[i, KIN_AXIS + k] * qdd
        body_force(body_kin, i, work)


@njit(cache=True, fastmath=FASTMATH)
def rnea_kernel(topology: np.ndarray, body_kin: np.ndarray, gravity: np.ndarray, q: np.ndarray,
                v: np.ndarray, a: np.ndarray, work: np.ndarray, tau: np.ndarray) -> int:
    """τ = M(q) a + C(q, v) v + N(q), floating base included (see the module doc)."""
    if not all_finite(q):
        return STATUS_BAD_Q
    if not all_finite(v):
        return STATUS_BAD_V
    if not all_finite(a):
        return STATUS_BAD_A
    forward_velocity_pass(topology, body_kin, gravity, q, v, a, work)
    nb = topology.shape[0]
    for i in range(nb - 1, 0, -1):
        row = work[i]
        acc = 0.0
        for k in range(6):
            acc += body_kin[i, KIN_AXIS + k] * row[W_F + k]
        tau[topology[i, TOPO_IV]] = acc
        force_to_parent_add(work, i, row, W_F, work[topology[i, TOPO_PARENT]], W_F)
    for k in range(6):
        tau[k] = work[0, W_F + k]
    return STATUS_OK


_NAMES = ("q", "v", "a")


def rnea(model: Model, data: Data, q: Array, v: Array, a: Array) -> Array:
    """Inverse dynamics τ = M(q) a + C(q, v) v + N(q) (``data.tau``, nv).

    Lie-group recursive Newton–Euler (Park, Bobrow & Ploen 1995). The first six
    entries are the base wrench (f, τ) in the base frame, as in Pinocchio.
    """
    q = check_vector(q, model.nq, "q")
    v = check_vector(v, model.nv, "v")
    a = check_vector(a, model.nv, "a")
    status = rnea_kernel(model.topology, model.body_kin, model.gravity, q, v, a,
                         data.body_work, data.tau)
    raise_status(status, _NAMES)
    return data.tau


def nonlinear_effects(model: Model, data: Data, q: Array, v: Array) -> Array:
    """h(q, v) = C(q, v) v + N(q): RNEA with zero acceleration (``data.nle``)."""
    q = check_vector(q, model.nq, "q")
    v = check_vector(v, model.nv, "v")
    status = rnea_kernel(model.topology, model.body_kin, model.gravity, q, v,
                         data.zero_v, data.body_work, data.nle)
    raise_status(status, _NAMES)
    return data.nle


def gravity_torques(model: Model, data: Data, q: Array) -> Array:
    """N(q) = ∂V/∂q, the generalized gravity (paper eq. 9): RNEA with v = a = 0 (``data.g``)."""
    q = check_vector(q, model.nq, "q")
    zero = data.zero_v
    status = rnea_kernel(model.topology, model.body_kin, model.gravity, q, zero, zero,
                         data.body_work, data.g)
    raise_status(status, _NAMES)
    return data.g
