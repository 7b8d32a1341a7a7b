"""Configuration-space operations for the free-flyer layout (Pinocchio's conventions).

``q = [x, y, z, qx, qy, qz, qw, θ…]`` lives on SE(3) × Rⁿ; ``v`` is a tangent
vector ``[v_local, ω_local, θ̇…]``. Integration moves the base along the SE(3)
exponential of its body twist, ``g ← g e^{V̂ dt}`` (MLS eq. 2.36), so that a pose
never leaves the group, as ``pinocchio.integrate`` does.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from . import lie
from .model import Model

Array = NDArray[np.float64]


def base_pose(q: Array) -> Array:
    """The base pose g_b (4×4) of a configuration."""
    return lie.transform(lie.quat_to_rotation(q[3:7]), q[:3])


def integrate(model: Model, q: Array, v: Array, dt: float = 1.0) -> Array:
    """q ⊕ v·dt: base ``g e^{(v_b dt)^}``, joints θ + θ̇ dt (a new array)."""
    q = np.asarray(q, dtype=float)
    v = np.asarray(v, dtype=float)
    if q.shape != (model.nq,) or v.shape != (model.nv,):
        raise ValueError(f"q must have shape ({model.nq},) and v ({model.nv},), got {q.shape}, {v.shape}")
    g = base_pose(q) @ lie.exp_se3(v[:6] * dt)
    out = np.empty(model.nq)
    out[:3] = g[:3, 3]
    out[3:7] = lie.rotation_to_quat(g[:3, :3])
    out[7:] = q[7:] + v[6:] * dt
    return out


def difference(model: Model, q0: Array, q1: Array) -> Array:
    """The tangent vector v with integrate(q0, v) = q1: base log(g0⁻¹ g1), joints θ1 − θ0."""
    q0 = np.asarray(q0, dtype=float)
    q1 = np.asarray(q1, dtype=float)
    out = np.empty(model.nv)
    out[:6] = lie.log_se3(lie.inverse(base_pose(q0)) @ base_pose(q1))
    out[6:] = q1[7:] - q0[7:]
    return out


def random_configuration(model: Model, rng: np.random.Generator, base_range: float = 1.0) -> Array:
    """A random q: base position in [−base_range, base_range]³, uniform orientation,
    joints uniform within their limits ([−π, π] where a joint has none)."""
    q = np.empty(model.nq)
    q[:3] = rng.uniform(-base_range, base_range, 3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    lo = np.where(np.isfinite(model.q_lower), model.q_lower, -np.pi)
    hi = np.where(np.isfinite(model.q_upper), model.q_upper, np.pi)
    q[7:] = rng.uniform(lo, hi)
    return q
