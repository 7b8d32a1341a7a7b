"""Floating-base forward dynamics: the articulated-body algorithm on SE(3), O(n).

Featherstone's articulated-body algorithm written in the Lie-group notation of
Park, Bobrow & Ploen (1995) and Ploen's thesis (the seed paper's refs. [7], [18]),
with the free-floating root of Featherstone's "Rigid Body Dynamics Algorithms"
(2008), §9.2. It replaces the seed paper's §IV-B propagation (eqs. 11–21), which
leaves H_v, H_w and Hd_i undefined. With T_{λ,i} = X_i e^{[A_i]θ_i} and
X = Ad_{T_{λ,i}⁻¹}:

pass 1 (i = 0 … n):  V_i = X V_λ + A_i θ̇_i,   c_i = ad_{V_i} A_i θ̇_i,
                     Î_i = G_i,   p̂_i = −ad_{V_i}ᵀ G_i V_i − F^ext_i
pass 2 (i = n … 1):  U_i = Î_i A_i,  D_i = A_iᵀ U_i,  u_i = τ_i − A_iᵀ p̂_i,
                     Iᵃ = Î_i − U_i U_iᵀ / D_i,   pᵃ = p̂_i + Iᵃ c_i + U_i u_i / D_i,
                     Î_λ += Xᵀ Iᵃ X,   p̂_λ += Xᵀ pᵃ
pass 3:              V̇_0 = Î_0⁻¹ (τ_base − p̂_0)   (6 × 6 Cholesky solve)
                     i = 1 … n:  V̇' = X V̇_λ + c_i,  θ̈_i = (u_i − U_iᵀ V̇') / D_i,
                                 V̇_i = V̇' + A_i θ̈_i

Gravity enters as an upward acceleration of the base (V̇ is measured in a
free-falling frame), so the returned base acceleration is V̇_0 + (R_bᵀ g, 0).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ._spatial import (
    FASTMATH,
    STATUS_BAD_Q,
    STATUS_BAD_V,
    STATUS_OK,
    W_A,
    W_P,
    W_V,
    all_finite,
    child_velocity,
    force_to_parent_add,
    joint_transform,
    motion_to_child,
)
from .kinematics import check_vector, raise_status
from .model import KIN_AXIS, KIN_G6, TOPO_AXIS, TOPO_IV, TOPO_PARENT, Data, Model
from .rnea import base_transform, gyroscopic_force

Array = NDArray[np.float64]

# Columns of Data.aba_work (one row per body).
AB_I = 0  # 36: articulated inertia Î, row-major 6 × 6
AB_P = 36  # 6: articulated bias force p̂
AB_U = 42  # 6: U = Î A
AB_D = 48  # 1: D = Aᵀ U
AB_u = 49  # 1: u = τ − Aᵀ p̂
AB_C = 50  # 6: velocity-product acceleration c = ad_V A θ̇
AB_COLS = 56

STATUS_BAD_TAU = 4
STATUS_SINGULAR = 5  # status codes 1–3 are q, v, a (see _spatial)


@njit(cache=True, fastmath=FASTMATH)
def _inertia_to_6x6(body_kin: np.ndarray, i: int, ab: np.ndarray) -> None:
    """Î_i = G_i = [[m 1, −ĥ], [ĥ, I_o]] into ab[i, 0:36] (a copy of the model's row)."""
    row = ab[i]
    kin = body_kin[i]
    for k in range(36):
        row[AB_I + k] = kin[KIN_G6 + k]


@njit(cache=True, fastmath=FASTMATH)
def _mm(a, b):
    """3 × 3 product of row-major 9-tuples (kept in registers)."""
    return (a[0] * b[0] + a[1] * b[3] + a[2] * b[6], a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
            a[0] * b[2] + a[1] * b[5] + a[2] * b[8],
            a[3] * b[0] + a[4] * b[3] + a[5] * b[6], a[3] * b[1] + a[4] * b[4] + a[5] * b[7],
            a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
            a[6] * b[0] + a[7] * b[3] + a[8] * b[6], a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
            a[6] * b[2] + a[7] * b[5] + a[8] * b[8])


@njit(cache=True, fastmath=FASTMATH)
def _mmT(a, b):
    """a bᵀ for row-major 9-tuples."""
    return (a[0] * b[0] + a[1] * b[1] + a[2] * b[2], a[0] * b[3] + a[1] * b[4] + a[2] * b[5],
            a[0] * b[6] + a[1] * b[7] + a[2] * b[8],
            a[3] * b[0] + a[4] * b[1] + a[5] * b[2], a[3] * b[3] + a[4] * b[4] + a[5] * b[5],
            a[3] * b[6] + a[4] * b[7] + a[5] * b[8],
            a[6] * b[0] + a[7] * b[1] + a[8] * b[2], a[6] * b[3] + a[7] * b[4] + a[8] * b[5],
            a[6] * b[6] + a[7] * b[7] + a[8] * b[8])


@njit(cache=True, fastmath=FASTMATH)
def _block(I6: np.ndarray, o: int, r0: int, c0: int):
    """The 3 × 3 block I6[r0:r0+3, c0:c0+3] of a row-major 6 × 6 stored at I6[o:o+36]."""
    b = o + 6 * r0 + c0
    return (I6[b], I6[b + 1], I6[b + 2], I6[b + 6], I6[b + 7], I6[b + 8], I6[b + 12], I6[b + 13],
            I6[b + 14])


@njit(cache=True, fastmath=FASTMATH)
def _rot_sym(R, m):
    """R m Rᵀ for a symmetric m (row-major 9-tuples): 6 distinct entries."""
    t0 = R[0] * m[0] + R[1] * m[3] + R[2] * m[6]
    t1 = R[0] * m[1] + R[1] * m[4] + R[2] * m[7]
    t2 = R[0] * m[2] + R[1] * m[5] + R[2] * m[8]
    t3 = R[3] * m[0] + R[4] * m[3] + R[5] * m[6]
    t4 = R[3] * m[1] + R[4] * m[4] + R[5] * m[7]
    t5 = R[3] * m[2] + R[4] * m[5] + R[5] * m[8]
    t6 = R[6] * m[0] + R[7] * m[3] + R[8] * m[6]
    t7 = R[6] * m[1] + R[7] * m[4] + R[8] * m[7]
    t8 = R[6] * m[2] + R[7] * m[5] + R[8] * m[8]
    o00 = t0 * R[0] + t1 * R[1] + t2 * R[2]
    o01 = t0 * R[3] + t1 * R[4] + t2 * R[5]
    o02 = t0 * R[6] + t1 * R[7] + t2 * R[8]
    o11 = t3 * R[3] + t4 * R[4] + t5 * R[5]
    o12 = t3 * R[6] + t4 * R[7] + t5 * R[8]
    o22 = t6 * R[6] + t7 * R[7] + t8 * R[8]
    return (o00, o01, o02, o01, o11, o12, o02, o12, o22)


@njit(cache=True, fastmath=FASTMATH)
def articulated_to_parent_add(work: np.ndarray, i: int, Ia: np.ndarray, dst: np.ndarray, do: int) -> None:
    """dst[do:do+36] += Xᵀ Iᵃ X, X = Ad_{T_{λ,i}⁻¹}, Iᵃ a symmetric 6 × 6 (row-major at Ia[0:36]).

    Xᵀ = L diag(R, R) with L = [[1, 0], [p̂, 1]]: rotate each 3 × 3 block, then
    [[A, B], [Bᵀ, D]] ↦ [[A, E], [Eᵀ, D + p̂ B + (p̂ E)ᵀ]] with E = B − A p̂. Products with
    p̂ are cross products (a row a of A: a p̂ = a × p; a column b of B: p̂ b = p × b).
    """
    row = work[i]
    R = (row[0], row[1], row[2], row[3], row[4], row[5], row[6], row[7], row[8])
    px, py, pz = row[W_P], row[W_P + 1], row[W_P + 2]
    A = _rot_sym(R, _block(Ia, 0, 0, 0))
    B = _mmT(_mm(R, _block(Ia, 0, 0, 3)), R)
    D = _rot_sym(R, _block(Ia, 0, 3, 3))
    # E = B − A p̂, row by row: A[r] × p
    e = (B[0] - (A[1] * pz - A[2] * py), B[1] - (A[2] * px - A[0] * pz), B[2] - (A[0] * py - A[1] * px),
         B[3] - (A[4] * pz - A[5] * py), B[4] - (A[5] * px - A[3] * pz), B[5] - (A[3] * py - A[4] * px),
         B[6] - (A[7] * pz - A[8] * py), B[7] - (A[8] * px - A[6] * pz), B[8] - (A[6] * py - A[7] * px))
    # p̂ M column by column: p × M[:, j]
    pb = (py * B[6] - pz * B[3], py * B[7] - pz * B[4], py * B[8] - pz * B[5],
          pz * B[0] - px * B[6], pz * B[1] - px * B[7], pz * B[2] - px * B[8],
          px * B[3] - py * B[0], px * B[4] - py * B[1], px * B[5] - py * B[2])
    pe = (py * e[6] - pz * e[3], py * e[7] - pz * e[4], py * e[8] - pz * e[5],
          pz * e[0] - px * e[6], pz * e[1] - px * e[7], pz * e[2] - px * e[8],
          px * e[3] - py * e[0], px * e[4] - py * e[1], px * e[5] - py * e[2])
    for r in range(3):
        for c in range(3):
            k = 3 * r + c
            dst[do + 6 * r + c] += A[k]
            dst[do + 6 * r + 3 + c] += e[k]
            dst[do + 6 * (3 + c) + r] += e[k]
            dst[do + 6 * (3 + r) + 3 + c] += D[k] + pb[k] + pe[3 * c + r]


@njit(cache=True, fastmath=FASTMATH)
def _solve6_cholesky(Ia: np.ndarray, b: np.ndarray, x: np.ndarray, L: np.ndarray) -> bool:
    """Solve Ia x = b for the symmetric positive-definite 6 × 6 Ia (row-major) by Cholesky."""
    for r in range(6):
        for c in range(r + 1):
            acc = Ia[r * 6 + c]
            for k in range(c):
                acc -= L[r * 6 + k] * L[c * 6 + k]
            if r == c:
                if not acc > 0.0:
                    return False
                L[r * 6 + r] = np.sqrt(acc)
            else:
                L[r * 6 + c] = acc / L[c * 6 + c]
    for r in range(6):
        acc = b[r]
        for k in range(r):
            acc -= L[r * 6 + k] * x[k]
        x[r] = acc / L[r * 6 + r]
    for r in range(5, -1, -1):
        acc = x[r]
        for k in range(r + 1, 6):
            acc -= L[k * 6 + r] * x[k]
        x[r] = acc / L[r * 6 + r]
    return True


@njit(cache=True, fastmath=FASTMATH)
def aba_pass1(topology: np.ndarray, body_kin: np.ndarray, q: np.ndarray, v: np.ndarray, work: np.ndarray,
              ab: np.ndarray) -> None:
    """Pass 1: T_{λ,i}, V_i, c_i, Î_i = G_i and p̂_i = −ad_{V_i}ᵀ G_i V_i (no external wrench yet)."""
    nb = topology.shape[0]
    base_transform(q, work)
    for i in range(nb):
        row = work[i]
        abr = ab[i]
        if i == 0:
            for k in range(6):
                row[W_V + k] = v[k]
                abr[AB_C + k] = 0.0
        else:
            joint_transform(topology, body_kin, q, i, work)
            c = child_velocity(topology, body_kin, v, i, work)
            for k in range(6):
                abr[AB_C + k] = c[k]
        _inertia_to_6x6(body_kin, i, ab)
        gyroscopic_force(body_kin, i, work, abr, AB_P)


@njit(cache=True, fastmath=FASTMATH)
def aba_pass23(topology: np.ndarray, body_kin: np.ndarray, gravity: np.ndarray, tau: np.ndarray,
               fext: np.ndarray, armature: np.ndarray, work: np.ndarray, ab: np.ndarray,
               scratch: np.ndarray, qdd: np.ndarray) -> int:
    """Passes 2 and 3 after :func:`aba_pass1`; ``armature[i]`` is added to D_i (rotor inertia, or
    dt·k_d for damping treated implicitly)."""
    nb = topology.shape[0]
    for i in range(nb):
        for k in range(6):
            ab[i, AB_P + k] -= fext[i, k]
    for i in range(nb - 1, 0, -1):
        abr = ab[i]
        S = body_kin[i]
        D = armature[i]
        k = topology[i, TOPO_AXIS]
        u = tau[topology[i, TOPO_IV]]
        if k >= 0:
            # A_i = σ e_{3+k}: U is a column of Î, D and u single entries.
            sg = S[KIN_AXIS + 3 + k]
            for r in range(6):
                abr[AB_U + r] = sg * abr[AB_I + 6 * r + 3 + k]
            D += abr[AB_I + 7 * (3 + k)]
            u -= sg * abr[AB_P + 3 + k]
        else:
            for r in range(6):
                acc = 0.0
                for c in range(6):
                    acc += abr[AB_I + 6 * r + c] * S[KIN_AXIS + c]
                abr[AB_U + r] = acc
                D += S[KIN_AXIS + r] * acc
            for r in range(6):
                u -= S[KIN_AXIS + r] * abr[AB_P + r]
        if not D > 0.0:
            return STATUS_SINGULAR
        abr[AB_D] = D
        abr[AB_u] = u
        inv_d = 1.0 / D
        # Iᵃ = Î − U Uᵀ / D into scratch[0:36] (symmetric: upper half, mirrored);
        # pᵃ = p̂ + Iᵃ c + U u / D into scratch[36:42]
        for r in range(6):
            ur = abr[AB_U + r] * inv_d
            for c in range(r, 6):
                val = abr[AB_I + 6 * r + c] - ur * abr[AB_U + c]
                scratch[6 * r + c] = val
                scratch[6 * c + r] = val
        for r in range(6):
            acc = abr[AB_P + r] + abr[AB_U + r] * u * inv_d
            for c in range(6):
                acc += scratch[6 * r + c] * abr[AB_C + c]
            scratch[36 + r] = acc
        lam = topology[i, TOPO_PARENT]
        articulated_to_parent_add(work, i, scratch, ab[lam], AB_I)
        force_to_parent_add(work, i, scratch, 36, ab[lam], AB_P)
    ab0 = ab[0]
    for r in range(6):
        scratch[36 + r] = tau[r] - ab0[AB_P + r]
    if not _solve6_cholesky(ab0[AB_I:AB_I + 36], scratch[36:42], scratch[42:48], scratch[48:84]):
        return STATUS_SINGULAR
    row = work[0]
    for k in range(6):
        row[W_A + k] = scratch[42 + k]
        qdd[k] = scratch[42 + k]
    for c in range(3):
        qdd[c] += row[c] * gravity[0] + row[3 + c] * gravity[1] + row[6 + c] * gravity[2]
    for i in range(1, nb):
        row = work[i]
        abr = ab[i]
        motion_to_child(work, i, work[topology[i, TOPO_PARENT]], W_A, row, W_A)
        acc = abr[AB_u]
        for k in range(6):
            row[W_A + k] += abr[AB_C + k]
            acc -= abr[AB_U + k] * row[W_A + k]
        thdd = acc / abr[AB_D]
        for k in range(6):
            row[W_A + k] += body_kin[i, KIN_AXIS + k] * thdd
        qdd[topology[i, TOPO_IV]] = thdd
    return STATUS_OK


@njit(cache=True, fastmath=FASTMATH)
def aba_kernel(topology: np.ndarray, body_kin: np.ndarray, gravity: np.ndarray, q: np.ndarray,
               v: np.ndarray, tau: np.ndarray, fext: np.ndarray, armature: np.ndarray, work: np.ndarray,
               ab: np.ndarray, scratch: np.ndarray, qdd: np.ndarray) -> int:
    """q̈ = FD(q, v, τ, F^ext) by the floating-base ABA (module doc). fext: (nb, 6), body frames."""
    if not all_finite(q):
        return STATUS_BAD_Q
    if not all_finite(v):
        return STATUS_BAD_V
    if not all_finite(tau):
        return STATUS_BAD_TAU
    aba_pass1(topology, body_kin, q, v, work, ab)
    return aba_pass23(topology, body_kin, gravity, tau, fext, armature, work, ab, scratch, qdd)


_NAMES = ("q", "v", "a", "tau", "the articulated inertia (singular model)")


def aba(model: Model, data: Data, q: Array, v: Array, tau: Array, fext: Array | None = None) -> Array:
    """Forward dynamics a = M⁻¹(τ + Σ Jᵀ F^ext − h) by the floating-base ABA (``data.ddq``).

    ``tau`` (nv) has the base wrench in its first six entries (zero for a free
    base). ``fext`` (nbodies × 6), if given, is the external wrench (f, τ) on each
    body, expressed in that body's frame about its origin — Pinocchio's ``fext``
    convention (one ``Force`` per joint, in the joint frame). The result uses the
    layout of ``v``: base body-twist derivative, then θ̈.
    """
    q = check_vector(q, model.nq, "q")
    v = check_vector(v, model.nv, "v")
    tau = check_vector(tau, model.nv, "tau")
    if fext is None:
        fext = data.fext_zero
    else:
        fext = np.ascontiguousarray(fext, dtype=np.float64)
        if fext.shape != (model.nbodies, 6):
            raise ValueError(f"fext must have shape ({model.nbodies}, 6), got {fext.shape}")
        if not np.all(np.isfinite(fext)):
            raise ValueError("fext contains NaN or inf")
    status = aba_kernel(model.topology, model.body_kin, model.gravity, q, v, tau, fext, data.zero_nb,
                        data.body_work, data.aba_work, data.aba_scratch, data.ddq)
    raise_status(status, _NAMES)
    return data.ddq
