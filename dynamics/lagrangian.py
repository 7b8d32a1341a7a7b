"""The seed paper's Lagrangian inverse dynamics (eqs. 5–10), completed with Coriolis terms.

This is the readable O(n²) reference, in numpy, built only from the POE
kinematics (paper eq. 8) and twist Jacobians (eq. 4) of :mod:`dynamics.kinematics`;
it shares no code with the recursive kernels (:mod:`dynamics.rnea`,
:mod:`dynamics.crba`), so the two check each other.

* Mass matrix (eq. 5): ``M(q) = Σ_i J_iᵀ M_i J_i`` with J_i the body Jacobian of
  link i's COG frame (principal axes, eq. 2) and ``M_i = diag(m_i 1, I_xi, I_yi, I_zi)``
  (eq. 3). With the floating base the sum runs over every body, the base included.
* Potential (eq. 7) ``V(q) = −Σ m_i gᵀ c_i(q)`` (= Σ m_i g h_i for g = −g e_z) and
  its gradient (eq. 9) ``N = ∂V/∂q = −Σ m_i J_{c,i}ᵀ g``.
* Eq. 10, ``Γ = M θ̈ + N``, leaves out the velocity terms. The complete equation
  of motion is ``Γ = M(q) a + C(q, v) v + N(q)`` with, from Lagrange's equations
  in body coordinates (Park, Bobrow & Ploen 1995, §4),
  ``C(q, v) = Σ_i J_iᵀ (M_i J̇_i + M_i ad_{V_i} − ad_{V_i}ᵀ M_i) J_i``, V_i = J_i v,
  for which ``Ṁ − 2C`` is skew-symmetric (checked in the tests).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from . import lie
from .kinematics import check_vector, forward_kinematics
from .model import TOPO_IV, Data, Model

Array = NDArray[np.float64]


def _cog_jacobians(model: Model, data: Data, q: Array):
    """World COG frames g_ci, spatial Jacobians J^s_i and COG body Jacobians J_i (eq. 4)."""
    forward_kinematics(model, data, q)
    nb, nv = model.nbodies, model.nv
    iv = model.topology[:, TOPO_IV]
    Js = np.zeros((nb, 6, nv))
    Js[0, :, :6] = lie.adjoint(data.poe[0])
    for i in range(1, nb):
        Js[i] = Js[model.parent[i]]
        Js[i, :, iv[i]] = data.joint_twists[i]
    g_cog = data.oMi @ model.cog_placement
    Jb = np.stack([lie.adjoint(lie.inverse(g_cog[i])) @ Js[i] for i in range(nb)])
    return g_cog, Js, Jb


def _link_inertias(model: Model) -> Array:
    """M_i = diag(m_i, m_i, m_i, I_xi, I_yi, I_zi) in the principal COG frame (paper eq. 3)."""
    G = np.zeros((model.nbodies, 6, 6))
    for i in range(model.nbodies):
        G[i] = np.diag(np.concatenate([np.full(3, model.mass[i]), model.principal_inertia[i]]))
    return G


def lagrangian_mass_matrix(model: Model, data: Data, q: Array) -> Array:
    """M(q) = Σ J_iᵀ M_i J_i (seed paper eq. 5), a new nv × nv array."""
    q = check_vector(q, model.nq, "q")
    _, _, Jb = _cog_jacobians(model, data, q)
    G = _link_inertias(model)
    return np.einsum("bki,bkl,blj->ij", Jb, G, Jb)


def potential_energy(model: Model, data: Data, q: Array) -> float:
    """V(q) = −Σ m_i gᵀ c_i(q) (seed paper eq. 7; h_i the height of COG_i)."""
    q = check_vector(q, model.nq, "q")
    forward_kinematics(model, data, q)
    c = (data.oMi @ model.cog_placement)[:, :3, 3]
    return float(-np.sum(model.mass * (c @ model.gravity)))


def potential_gradient(model: Model, data: Data, q: Array) -> Array:
    """N(q) = ∂V/∂q = −Σ m_i J_{c,i}ᵀ g (seed paper eq. 9), a new nv array.

    J_{c,i} = R_ci J_i[0:3] maps v to the world velocity of COG i; for the base
    coordinates ∂/∂q is the derivative along the base body twist.
    """
    q = check_vector(q, model.nq, "q")
    g_cog, _, Jb = _cog_jacobians(model, data, q)
    N = np.zeros(model.nv)
    for i in range(model.nbodies):
        Jc = g_cog[i, :3, :3] @ Jb[i, :3]
        N -= model.mass[i] * (Jc.T @ model.gravity)
    return N


def coriolis_matrix(model: Model, data: Data, q: Array, v: Array) -> Array:
    """C(q, v) with C v the Coriolis and centrifugal forces (missing from paper eq. 10).

    ``C = Σ J_iᵀ (M_i J̇_i + M_i ad_{V_i} − ad_{V_i}ᵀ M_i) J_i``; the time derivative of
    the body Jacobian is ``J̇_i = Ad_{g_ci⁻¹} J̇^s_i − ad_{V_i} J_i`` and that of the
    spatial Jacobian's columns ``ad_{V^s} ξ'`` with V^s the spatial velocity of the
    body that carries the axis (the parent body, or the base for its 6 columns).
    """
    q = check_vector(q, model.nq, "q")
    v = check_vector(v, model.nv, "v")
    g_cog, Js, Jb = _cog_jacobians(model, data, q)
    G = _link_inertias(model)
    nb = model.nbodies
    iv = model.topology[:, TOPO_IV]
    Vs = Js @ v  # spatial velocity of every body
    dJs = np.zeros_like(Js)
    dJs[0, :, :6] = lie.ad(Vs[0]) @ Js[0, :, :6]
    for i in range(1, nb):
        dJs[i] = dJs[model.parent[i]]
        dJs[i, :, iv[i]] = lie.ad(Vs[model.parent[i]]) @ data.joint_twists[i]
    C = np.zeros((model.nv, model.nv))
    for i in range(nb):
        Vb = Jb[i] @ v
        adV = lie.ad(Vb)
        dJb = lie.adjoint(lie.inverse(g_cog[i])) @ dJs[i] - adV @ Jb[i]
        C += Jb[i].T @ (G[i] @ dJb + (G[i] @ adV - adV.T @ G[i]) @ Jb[i])
    return C


def lagrangian_inverse_dynamics(model: Model, data: Data, q: Array, v: Array, a: Array) -> Array:
    """Γ = M(q) a + C(q, v) v + N(q): eq. 10 with the Coriolis term it omits (a new array)."""
    a = check_vector(a, model.nv, "a")
    return (lagrangian_mass_matrix(model, data, q) @ a + coriolis_matrix(model, data, q, v) @ v
            + potential_gradient(model, data, q))
