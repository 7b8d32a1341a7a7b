"""Scalar spatial-algebra helpers for the compiled kernels (numba, no allocation).

Each helper reads and writes rows of contiguous float64 arrays so that a whole
recursion stays inside one compiled call. Conventions as in :mod:`dynamics.lie`:
twists (v, ω), wrenches (f, τ), rotations stored row-major in 9 consecutive
entries. Body rows follow ``Data.body_work``: ``[0:9] R_{λ,i}``, ``[9:12] p_{λ,i}``,
``[12:18] V_i``, ``[18:24] V̇_i``, ``[24:30] F_i``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .model import (
    KIN_AXIS,
    KIN_H,
    KIN_INERTIA,
    KIN_MASS,
    KIN_POS,
    KIN_ROT,
    TOPO_AXIS,
    TOPO_IQ,
    TOPO_IV,
    TOPO_PARENT,
    TOPO_TYPE,
)

# Fused multiply-add only: no reassociation, NaN and inf semantics kept (the divergence checks rely
# on them), deterministic on a given machine.
FASTMATH = {"contract"}

W_R = 0
W_P = 9
W_V = 12
W_A = 18
W_F = 24

STATUS_OK = 0
STATUS_BAD_Q = 1
STATUS_BAD_V = 2
STATUS_BAD_A = 3


@njit(cache=True, fastmath=FASTMATH)
def all_finite(x: np.ndarray) -> bool:
    for k in range(x.shape[0]):
        if not math.isfinite(x[k]):
            return False
    return True


@njit(cache=True, fastmath=FASTMATH)
def quat_to_rot(q: np.ndarray):
    """Row-major rotation (9-tuple) of the quaternion q[3:7] = (x, y, z, w), normalised first."""
    x, y, z, w = q[3], q[4], q[5], q[6]
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x /= n
    y /= n
    z /= n
    w /= n
    return (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w),
            2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w),
            2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y))


@njit(cache=True, fastmath=FASTMATH)
def quat_to_rot_into(q: np.ndarray, out: np.ndarray, o: int) -> None:
    """The rotation of :func:`quat_to_rot` into out[o:o+9]."""
    rot = quat_to_rot(q)
    for k in range(9):
        out[o + k] = rot[k]


@njit(cache=True, fastmath=FASTMATH)
def joint_transform(topology: np.ndarray, body_kin: np.ndarray, q: np.ndarray, i: int,
                    work: np.ndarray) -> None:
    """T_{λ,i}(θ) = X_i e^{[A_i] θ} into work[i, 0:12] (Park–Bobrow–Ploen 1995, eq. 2).

    A revolute axis passes through the body origin, so e^{[A]θ} is a pure
    rotation (Rodrigues, MLS eq. 2.14); a prismatic one a pure translation.
    """
    theta = q[topology[i, TOPO_IQ]]
    kin = body_kin[i]
    row = work[i]
    k = topology[i, TOPO_AXIS]
    if k >= 0:
        # X_i's rotation is 1 and A_i = (0, ±e_k): a rotation about a coordinate axis.
        s = math.sin(theta) * kin[KIN_AXIS + 3 + k]
        c = math.cos(theta)
        a = (k + 1) % 3
        b = (k + 2) % 3
        for r in range(9):
            row[r] = 0.0
        row[4 * k] = 1.0
        row[4 * a] = c
        row[4 * b] = c
        row[3 * a + b] = -s
        row[3 * b + a] = s
        for r in range(3):
            row[W_P + r] = kin[KIN_POS + r]
        return
    if topology[i, TOPO_TYPE] == 1:
        wx, wy, wz = kin[KIN_AXIS + 3], kin[KIN_AXIS + 4], kin[KIN_AXIS + 5]
        s = math.sin(theta)
        c1 = 1.0 - math.cos(theta)
        # E = I + s ŵ + (1 − c) ŵ²,  ŵ² = w wᵀ − I for a unit axis.
        e00 = 1.0 + c1 * (wx * wx - 1.0)
        e11 = 1.0 + c1 * (wy * wy - 1.0)
        e22 = 1.0 + c1 * (wz * wz - 1.0)
        e01 = c1 * wx * wy - s * wz
        e10 = c1 * wx * wy + s * wz
        e02 = c1 * wx * wz + s * wy
        e20 = c1 * wx * wz - s * wy
        e12 = c1 * wy * wz - s * wx
        e21 = c1 * wy * wz + s * wx
        for r in range(3):
            a0 = kin[KIN_ROT + 3 * r]
            a1 = kin[KIN_ROT + 3 * r + 1]
            a2 = kin[KIN_ROT + 3 * r + 2]
            row[3 * r] = a0 * e00 + a1 * e10 + a2 * e20
            row[3 * r + 1] = a0 * e01 + a1 * e11 + a2 * e21
            row[3 * r + 2] = a0 * e02 + a1 * e12 + a2 * e22
            row[W_P + r] = kin[KIN_POS + r]
    else:
        vx, vy, vz = kin[KIN_AXIS], kin[KIN_AXIS + 1], kin[KIN_AXIS + 2]
        for r in range(3):
            a0 = kin[KIN_ROT + 3 * r]
            a1 = kin[KIN_ROT + 3 * r + 1]
            a2 = kin[KIN_ROT + 3 * r + 2]
            row[3 * r] = a0
            row[3 * r + 1] = a1
            row[3 * r + 2] = a2
            row[W_P + r] = kin[KIN_POS + r] + (a0 * vx + a1 * vy + a2 * vz) * theta


@njit(cache=True, fastmath=FASTMATH)
def child_velocity(topology: np.ndarray, body_kin: np.ndarray, v: np.ndarray, i: int, work: np.ndarray):
    """V_i = Ad_{T_{λ,i}⁻¹} V_λ + A_i θ̇_i into work[i, W_V:W_V+6] (Park–Bobrow–Ploen eq. 22) and the
    velocity-product acceleration c_i = ad_{V_i} A_i θ̇_i = (ω × s_v + v × s_ω, ω × s_ω), returned as a
    6-tuple. Needs T_{λ,i} in work[i] (:func:`joint_transform`)."""
    row = work[i]
    motion_to_child(work, i, work[topology[i, TOPO_PARENT]], W_V, row, W_V)
    qd = v[topology[i, TOPO_IV]]
    sv0 = body_kin[i, KIN_AXIS] * qd
    sv1 = body_kin[i, KIN_AXIS + 1] * qd
    sv2 = body_kin[i, KIN_AXIS + 2] * qd
    sw0 = body_kin[i, KIN_AXIS + 3] * qd
    sw1 = body_kin[i, KIN_AXIS + 4] * qd
    sw2 = body_kin[i, KIN_AXIS + 5] * qd
    row[W_V] += sv0
    row[W_V + 1] += sv1
    row[W_V + 2] += sv2
    row[W_V + 3] += sw0
    row[W_V + 4] += sw1
    row[W_V + 5] += sw2
    vx, vy, vz = row[W_V], row[W_V + 1], row[W_V + 2]
    wx, wy, wz = row[W_V + 3], row[W_V + 4], row[W_V + 5]
    return (wy * sv2 - wz * sv1 + vy * sw2 - vz * sw1, wz * sv0 - wx * sv2 + vz * sw0 - vx * sw2,
            wx * sv1 - wy * sv0 + vx * sw1 - vy * sw0, wy * sw2 - wz * sw1, wz * sw0 - wx * sw2, wx * sw1 - wy * sw0)


@njit(cache=True, fastmath=FASTMATH)
def motion_to_child(work: np.ndarray, i: int, src: np.ndarray, so: int, dst: np.ndarray, do: int) -> None:
    """dst = Ad_{T_{λ,i}⁻¹} src: a twist of the parent frame in body i's frame (MLS eq. 2.58).

    ω_i = Rᵀ ω_λ,  v_i = Rᵀ (v_λ − p × ω_λ).
    """
    row = work[i]
    vx, vy, vz = src[so], src[so + 1], src[so + 2]
    wx, wy, wz = src[so + 3], src[so + 4], src[so + 5]
    px, py, pz = row[W_P], row[W_P + 1], row[W_P + 2]
    ux = vx - (py * wz - pz * wy)
    uy = vy - (pz * wx - px * wz)
    uz = vz - (px * wy - py * wx)
    for c in range(3):
        r0, r1, r2 = row[c], row[3 + c], row[6 + c]
        dst[do + c] = r0 * ux + r1 * uy + r2 * uz
        dst[do + 3 + c] = r0 * wx + r1 * wy + r2 * wz


@njit(cache=True, fastmath=FASTMATH)
def force_to_parent_add(work: np.ndarray, i: int, src: np.ndarray, so: int, dst: np.ndarray,
                        do: int) -> None:
    """dst += Ad_{T_{λ,i}⁻¹}ᵀ src: a wrench of body i expressed in its parent's frame.

    f_λ = R f_i,  τ_λ = R τ_i + p × f_λ (the dual of :func:`motion_to_child`).
    """
    row = work[i]
    fx, fy, fz = src[so], src[so + 1], src[so + 2]
    tx, ty, tz = src[so + 3], src[so + 4], src[so + 5]
    px, py, pz = row[W_P], row[W_P + 1], row[W_P + 2]
    gx = row[0] * fx + row[1] * fy + row[2] * fz
    gy = row[3] * fx + row[4] * fy + row[5] * fz
    gz = row[6] * fx + row[7] * fy + row[8] * fz
    dst[do] += gx
    dst[do + 1] += gy
    dst[do + 2] += gz
    dst[do + 3] += row[0] * tx + row[1] * ty + row[2] * tz + (py * gz - pz * gy)
    dst[do + 4] += row[3] * tx + row[4] * ty + row[5] * tz + (pz * gx - px * gz)
    dst[do + 5] += row[6] * tx + row[7] * ty + row[8] * tz + (px * gy - py * gx)


@njit(cache=True, fastmath=FASTMATH)
def inertia_times(m: float, h: np.ndarray, ho: int, I: np.ndarray, io: int, x: np.ndarray,
                  xo: int, out: np.ndarray, oo: int) -> None:
    """out = G x for the spatial inertia G = [[m 1, −ĥ], [ĥ, I_o]], h = m c.

    f = m v − h × ω,  τ = h × v + I_o ω  (paper eq. 3 moved from the COG to the body origin by Ad, MLS §4.3).
    """
    vx, vy, vz = x[xo], x[xo + 1], x[xo + 2]
    wx, wy, wz = x[xo + 3], x[xo + 4], x[xo + 5]
    hx, hy, hz = h[ho], h[ho + 1], h[ho + 2]
    out[oo] = m * vx - (hy * wz - hz * wy)
    out[oo + 1] = m * vy - (hz * wx - hx * wz)
    out[oo + 2] = m * vz - (hx * wy - hy * wx)
    out[oo + 3] = (hy * vz - hz * vy) + I[io] * wx + I[io + 1] * wy + I[io + 2] * wz
    out[oo + 4] = (hz * vx - hx * vz) + I[io + 3] * wx + I[io + 4] * wy + I[io + 5] * wz
    out[oo + 5] = (hx * vy - hy * vx) + I[io + 6] * wx + I[io + 7] * wy + I[io + 8] * wz


@njit(cache=True, fastmath=FASTMATH)
def body_inertia_times(body_kin: np.ndarray, i: int, x: np.ndarray, xo: int, out: np.ndarray,
                       oo: int) -> None:
    """out = G_i x with body i's own spatial inertia (see :func:`inertia_times`)."""
    kin = body_kin[i]
    inertia_times(kin[KIN_MASS], kin, KIN_H, kin, KIN_INERTIA, x, xo, out, oo)


@njit(cache=True, fastmath=FASTMATH)
def inertia_to_parent_add(work: np.ndarray, i: int, src: np.ndarray, dst: np.ndarray) -> None:
    """dst += the inertia src = (m, h, I_o) of body i moved into its parent's frame.

    Congruence Ad_{T⁻¹}ᵀ G Ad_{T⁻¹} (Park–Bobrow–Ploen 1995, eq. 33), done on the
    10 parameters: h' = R h + m p and, with h_r = R h,
    I_o' = R I_o Rᵀ − (p h_rᵀ + h_r pᵀ) + 2 (p·h_r) 1 − m (p pᵀ − |p|² 1)
    (the parallel-axis theorem).
    """
    row = work[i]
    m = src[0]
    px, py, pz = row[W_P], row[W_P + 1], row[W_P + 2]
    hx = row[0] * src[1] + row[1] * src[2] + row[2] * src[3]
    hy = row[3] * src[1] + row[4] * src[2] + row[5] * src[3]
    hz = row[6] * src[1] + row[7] * src[2] + row[8] * src[3]
    ph = px * hx + py * hy + pz * hz
    pp = px * px + py * py + pz * pz
    dst[0] += m
    dst[1] += hx + m * px
    dst[2] += hy + m * py
    dst[3] += hz + m * pz
    # B = I_o Rᵀ, then R B (both 3×3, unrolled over k by LLVM).
    b00 = src[4] * row[0] + src[5] * row[1] + src[6] * row[2]
    b01 = src[4] * row[3] + src[5] * row[4] + src[6] * row[5]
    b02 = src[4] * row[6] + src[5] * row[7] + src[6] * row[8]
    b10 = src[7] * row[0] + src[8] * row[1] + src[9] * row[2]
    b11 = src[7] * row[3] + src[8] * row[4] + src[9] * row[5]
    b12 = src[7] * row[6] + src[8] * row[7] + src[9] * row[8]
    b20 = src[10] * row[0] + src[11] * row[1] + src[12] * row[2]
    b21 = src[10] * row[3] + src[11] * row[4] + src[12] * row[5]
    b22 = src[10] * row[6] + src[11] * row[7] + src[12] * row[8]
    diag = 2.0 * ph + m * pp
    # Row r of R B, minus (p h_rᵀ + h_r pᵀ + m p pᵀ), plus diag on the diagonal.
    c0 = row[0] * b00 + row[1] * b10 + row[2] * b20
    c1 = row[0] * b01 + row[1] * b11 + row[2] * b21
    c2 = row[0] * b02 + row[1] * b12 + row[2] * b22
    dst[4] += c0 - (2.0 * px * hx + m * px * px) + diag
    dst[5] += c1 - (px * hy + hx * py + m * px * py)
    dst[6] += c2 - (px * hz + hx * pz + m * px * pz)
    c0 = row[3] * b00 + row[4] * b10 + row[5] * b20
    c1 = row[3] * b01 + row[4] * b11 + row[5] * b21
    c2 = row[3] * b02 + row[4] * b12 + row[5] * b22
    dst[7] += c0 - (py * hx + hy * px + m * py * px)
    dst[8] += c1 - (2.0 * py * hy + m * py * py) + diag
    dst[9] += c2 - (py * hz + hy * pz + m * py * pz)
    c0 = row[6] * b00 + row[7] * b10 + row[8] * b20
    c1 = row[6] * b01 + row[7] * b11 + row[8] * b21
    c2 = row[6] * b02 + row[7] * b12 + row[8] * b22
    dst[10] += c0 - (pz * hx + hz * px + m * pz * px)
    dst[11] += c1 - (pz * hy + hz * py + m * pz * py)
    dst[12] += c2 - (2.0 * pz * hz + m * pz * pz) + diag
