"""Joint-space mass matrix by the composite-rigid-body algorithm on SE(3).

Walker & Orin's composite-rigid-body method written in the Lie-group notation of
Park, Bobrow & Ploen (1995): with T_{λ,i} = X_i e^{[A_i] θ_i},

    Ĝ_i = G_i + Σ_{children c} Ad_{T_{i,c}⁻¹}ᵀ Ĝ_c Ad_{T_{i,c}⁻¹}      (composite inertia)
    M_jj = A_jᵀ Ĝ_j A_j, and for every ancestor i of j, with F = Ĝ_j A_j carried up
    the tree by Ad_{T⁻¹}ᵀ to body i:  M_ij = M_ji = A_iᵀ F,

and the floating-base block M[0:6, 0:6] = Ĝ_0, the composite inertia of the whole
robot in the base frame. The result equals the paper's M = Σ J_iᵀ M_i J_i (eq. 5),
computed independently in :mod:`dynamics.lagrangian`.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ._spatial import (
    FASTMATH,
    STATUS_BAD_Q,
    STATUS_OK,
    W_P,
    all_finite,
    inertia_times,
    inertia_to_parent_add,
    joint_transform,
)
from .kinematics import check_vector, raise_status
from .model import KIN_AXIS, KIN_H, KIN_INERTIA, KIN_MASS, TOPO_IV, TOPO_PARENT, Data, Model

Array = NDArray[np.float64]


@njit(cache=True, fastmath=FASTMATH)
def composite_inertias(topology: np.ndarray, body_kin: np.ndarray, q: np.ndarray,
                       work: np.ndarray, composite: np.ndarray) -> None:
    """Ĝ_i of every subtree, in its body frame, as (m, h, I_o) rows of ``composite``."""
    nb = topology.shape[0]
    for i in range(1, nb):
        joint_transform(topology, body_kin, q, i, work)
    for i in range(nb):
        composite[i, 0] = body_kin[i, KIN_MASS]
        for k in range(3):
            composite[i, 1 + k] = body_kin[i, KIN_H + k]
        for k in range(9):
            composite[i, 4 + k] = body_kin[i, KIN_INERTIA + k]
    for i in range(nb - 1, 0, -1):
        inertia_to_parent_add(work, i, composite[i], composite[topology[i, TOPO_PARENT]])


@njit(cache=True, fastmath=FASTMATH)
def axis_dot(body_kin: np.ndarray, i: int, f0: float, f1: float, f2: float, t0: float, t1: float,
             t2: float) -> float:
    """A_iᵀ F: the joint-axis component of a wrench."""
    a = body_kin[i]
    return (a[KIN_AXIS] * f0 + a[KIN_AXIS + 1] * f1 + a[KIN_AXIS + 2] * f2
            + a[KIN_AXIS + 3] * t0 + a[KIN_AXIS + 4] * t1 + a[KIN_AXIS + 5] * t2)


@njit(cache=True, fastmath=FASTMATH)
def crba_kernel(topology: np.ndarray, body_kin: np.ndarray, q: np.ndarray, work: np.ndarray,
                composite: np.ndarray, fbuf: np.ndarray, M: np.ndarray) -> int:
    """Fill the full symmetric M(q) (nv × nv)."""
    if not all_finite(q):
        return STATUS_BAD_Q
    composite_inertias(topology, body_kin, q, work, composite)
    nv = M.shape[0]
    for r in range(nv):
        for c in range(nv):
            M[r, c] = 0.0
    nb = topology.shape[0]
    for i in range(1, nb):
        j = topology[i, TOPO_IV]
        ci = composite[i]
        inertia_times(ci[0], ci, 1, ci, 4, body_kin[i], KIN_AXIS, fbuf[0], 0)
        f0, f1, f2 = fbuf[0, 0], fbuf[0, 1], fbuf[0, 2]
        t0, t1, t2 = fbuf[0, 3], fbuf[0, 4], fbuf[0, 5]
        M[j, j] = axis_dot(body_kin, i, f0, f1, f2, t0, t1, t2)
        k = i
        while True:
            # F ← Ad_{T_{λ,k}⁻¹}ᵀ F: f = R f, τ = R τ + p × f (kept in registers).
            row = work[k]
            g0 = row[0] * f0 + row[1] * f1 + row[2] * f2
            g1 = row[3] * f0 + row[4] * f1 + row[5] * f2
            g2 = row[6] * f0 + row[7] * f1 + row[8] * f2
            px, py, pz = row[W_P], row[W_P + 1], row[W_P + 2]
            u0 = row[0] * t0 + row[1] * t1 + row[2] * t2 + py * g2 - pz * g1
            u1 = row[3] * t0 + row[4] * t1 + row[5] * t2 + pz * g0 - px * g2
            u2 = row[6] * t0 + row[7] * t1 + row[8] * t2 + px * g1 - py * g0
            f0, f1, f2, t0, t1, t2 = g0, g1, g2, u0, u1, u2
            lam = topology[k, TOPO_PARENT]
            if lam == 0:
                M[0, j] = M[j, 0] = f0
                M[1, j] = M[j, 1] = f1
                M[2, j] = M[j, 2] = f2
                M[3, j] = M[j, 3] = t0
                M[4, j] = M[j, 4] = t1
                M[5, j] = M[j, 5] = t2
                break
            jl = topology[lam, TOPO_IV]
            val = axis_dot(body_kin, lam, f0, f1, f2, t0, t1, t2)
            M[jl, j] = val
            M[j, jl] = val
            k = lam
    c0 = composite[0]
    m = c0[0]
    hx, hy, hz = c0[1], c0[2], c0[3]
    for s in range(3):
        M[s, s] = m
    # [[m 1, −ĥ], [ĥ, I_o]]
    M[0, 4] = hz
    M[0, 5] = -hy
    M[1, 3] = -hz
    M[1, 5] = hx
    M[2, 3] = hy
    M[2, 4] = -hx
    M[4, 0] = hz
    M[5, 0] = -hy
    M[3, 1] = -hz
    M[5, 1] = hx
    M[3, 2] = hy
    M[4, 2] = -hx
    for r in range(3):
        for c in range(r, 3):
            sym = 0.5 * (c0[4 + 3 * r + c] + c0[4 + 3 * c + r])  # exactly symmetric M
            M[3 + r, 3 + c] = sym
            M[3 + c, 3 + r] = sym
    return STATUS_OK


def crba(model: Model, data: Data, q: Array) -> Array:
    """Joint-space mass matrix M(q), full and symmetric (``data.M``, nv × nv).

    Unlike Pinocchio's ``crba``, both triangles are filled.
    """
    q = check_vector(q, model.nq, "q")
    status = crba_kernel(model.topology, model.body_kin, q, data.body_work, data.composite,
                         data.fbuf, data.M)
    raise_status(status, ("q",))
    return data.M
