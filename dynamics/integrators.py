"""Compiled configuration updates on SE(3) × Rⁿ for the integrators.

The base pose never leaves SE(3): it moves by the exponential of its body twist,
``g ← g e^{ξ̂}`` (MLS eq. 2.36), written on the quaternion and position so that
the quaternion is renormalised after each product (no drift in the orientation,
and the translation follows the screw exactly).

Semi-implicit Euler (the paper's "Euler"):  v' = v + h a(q, v),  q' = q ⊕ h v'.
Runge–Kutta 4 (the paper's "Runge–Kutta"), as Munthe-Kaas' RKMK method on the
base: stages live in the exponential coordinates ψ of q ⊕ ψ around the step's
start, with ψ̇ = dexp⁻¹_{−ψ}(v) ≈ v + ½ ad_ψ v + 1/12 ad_ψ² v for the body twist v
(g = g₀ e^{ψ̂}, g⁻¹ġ = v̂) — the truncation that keeps the method 4th order
(Munthe-Kaas 1998, "Runge–Kutta methods on Lie groups").
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._spatial import FASTMATH, quat_to_rot


@njit(cache=True, fastmath=FASTMATH)
def integrate_into(q: np.ndarray, v: np.ndarray, h: float, out: np.ndarray) -> None:
    """out = q ⊕ h v: base g e^{(h v_b)^}, joints θ + h θ̇ (Pinocchio's ``integrate``)."""
    vx, vy, vz = h * v[0], h * v[1], h * v[2]
    wx, wy, wz = h * v[3], h * v[4], h * v[5]
    t2 = wx * wx + wy * wy + wz * wz
    t = math.sqrt(t2)
    if t < 1e-2:
        half = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0  # sin(t/2)/t
        ch = 1.0 - t2 / 8.0 + t2 * t2 / 384.0  # cos(t/2)
        a = 0.5 - t2 / 24.0 + t2 * t2 / 720.0  # (1 − cos t)/t²
        b = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0  # (t − sin t)/t³
    else:
        half = math.sin(0.5 * t) / t
        ch = math.cos(0.5 * t)
        a = (1.0 - math.cos(t)) / t2
        b = (t - math.sin(t)) / (t2 * t)
    # Translation in the base frame: V(w) v = v + a w × v + b w × (w × v)
    cx = wy * vz - wz * vy
    cy = wz * vx - wx * vz
    cz = wx * vy - wy * vx
    dx = wy * cz - wz * cy
    dy = wz * cx - wx * cz
    dz = wx * cy - wy * cx
    lx = vx + a * cx + b * dx
    ly = vy + a * cy + b * dy
    lz = vz + a * cz + b * dz
    # Base rotation R(q) applied to the local translation.
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = quat_to_rot(q)
    x, y, z, w = q[3], q[4], q[5], q[6]
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x /= n
    y /= n
    z /= n
    w /= n
    out[0] = q[0] + r00 * lx + r01 * ly + r02 * lz
    out[1] = q[1] + r10 * lx + r11 * ly + r12 * lz
    out[2] = q[2] + r20 * lx + r21 * ly + r22 * lz
    # q ⊗ (sin(t/2) ŵ, cos(t/2)), then renormalise.
    ex, ey, ez = half * wx, half * wy, half * wz
    nx = w * ex + x * ch + y * ez - z * ey
    ny = w * ey - x * ez + y * ch + z * ex
    nz = w * ez + x * ey - y * ex + z * ch
    nw = w * ch - x * ex - y * ey - z * ez
    m = math.sqrt(nx * nx + ny * ny + nz * nz + nw * nw)
    out[3] = nx / m
    out[4] = ny / m
    out[5] = nz / m
    out[6] = nw / m
    for k in range(7, q.shape[0]):
        out[k] = q[k] + h * v[k - 1]


@njit(cache=True, fastmath=FASTMATH)
def dexpinv_into(psi: np.ndarray, v: np.ndarray, out: np.ndarray) -> None:
    """out = ψ̇ = dexp⁻¹_{−ψ}(v) to third order on the base, v + ½[ψ, v] + 1/12 [ψ, [ψ, v]]; v on joints.

    For g = g₀ e^{ψ̂} with body twist v (g⁻¹ ġ = v̂): v = dexp_{−ψ}(ψ̇), hence the + sign.

    [ψ, v] = ad_ψ v = (ω_ψ × v_v + v_ψ × ω_v, ω_ψ × ω_v) in (v, ω) order.
    """
    pv0, pv1, pv2 = psi[0], psi[1], psi[2]
    pw0, pw1, pw2 = psi[3], psi[4], psi[5]
    a0 = pw1 * v[2] - pw2 * v[1] + pv1 * v[5] - pv2 * v[4]
    a1 = pw2 * v[0] - pw0 * v[2] + pv2 * v[3] - pv0 * v[5]
    a2 = pw0 * v[1] - pw1 * v[0] + pv0 * v[4] - pv1 * v[3]
    a3 = pw1 * v[5] - pw2 * v[4]
    a4 = pw2 * v[3] - pw0 * v[5]
    a5 = pw0 * v[4] - pw1 * v[3]
    b0 = pw1 * a2 - pw2 * a1 + pv1 * a5 - pv2 * a4
    b1 = pw2 * a0 - pw0 * a2 + pv2 * a3 - pv0 * a5
    b2 = pw0 * a1 - pw1 * a0 + pv0 * a4 - pv1 * a3
    b3 = pw1 * a5 - pw2 * a4
    b4 = pw2 * a3 - pw0 * a5
    b5 = pw0 * a4 - pw1 * a3
    out[0] = v[0] + 0.5 * a0 + b0 / 12.0
    out[1] = v[1] + 0.5 * a1 + b1 / 12.0
    out[2] = v[2] + 0.5 * a2 + b2 / 12.0
    out[3] = v[3] + 0.5 * a3 + b3 / 12.0
    out[4] = v[4] + 0.5 * a4 + b4 / 12.0
    out[5] = v[5] + 0.5 * a5 + b5 / 12.0
    for k in range(6, v.shape[0]):
        out[k] = v[k]
