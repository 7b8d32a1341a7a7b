"""Rigid-body motion on SO(3) and SE(3), in Murray, Li & Sastry's notation.

Twists are ``ξ = (v, ω)`` (linear part first) and wrenches ``F = (f, τ)``, as in
Murray, Li & Sastry, *A Mathematical Introduction to Robotic Manipulation* (1994),
referred to below as MLS, and in the seed paper (its eqs. 2, 4 and 8 use them).
Homogeneous transforms are 4×4 arrays ``g = [[R, p], [0, 1]]``.

These functions allocate and are meant for set-up code, tests and readable
reference implementations. The compiled hot paths use the scalar versions in
:mod:`dynamics._spatial`.

Small-angle branches use Taylor series wherever a closed form divides by θ,
so every function is accurate to about 1e-12 down to θ = 0.

>>> import numpy as np
>>> g = exp_se3(np.array([0.0, 0.0, 0.0, 0.0, 0.0, np.pi / 2]))
>>> np.allclose(g[:3, :3] @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
True
>>> np.allclose(log_se3(g), [0.0, 0.0, 0.0, 0.0, 0.0, np.pi / 2])
True
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]

# Below this angle the closed forms lose digits; the Taylor series used instead
# are truncated after the θ⁴ term, whose remainder is below 1e-16 here.
_SMALL = 1e-2


def hat3(w: ArrayLike) -> Array:
    """Skew-symmetric matrix ŵ with ŵ x = w × x (MLS §2.2, the hat operator)."""
    w = np.asarray(w, dtype=float)
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def vee3(W: ArrayLike) -> Array:
    """Inverse of :func:`hat3`: the vector of a skew-symmetric matrix."""
    W = np.asarray(W, dtype=float)
    return np.array([W[2, 1], W[0, 2], W[1, 0]])


def hat6(xi: ArrayLike) -> Array:
    """Twist ξ = (v, ω) to its 4×4 matrix ξ̂ = [[ω̂, v], [0, 0]] in se(3) (MLS §2.3, eq. 2.30)."""
    xi = np.asarray(xi, dtype=float)
    out = np.zeros((4, 4))
    out[:3, :3] = hat3(xi[3:])
    out[:3, 3] = xi[:3]
    return out


def vee6(X: ArrayLike) -> Array:
    """Inverse of :func:`hat6` (MLS §2.3)."""
    X = np.asarray(X, dtype=float)
    return np.concatenate([X[:3, 3], vee3(X[:3, :3])])


def _sin_over(theta: float) -> float:
    """sin θ / θ."""
    if theta < _SMALL:
        t2 = theta * theta
        return 1.0 - t2 / 6.0 + t2 * t2 / 120.0
    return np.sin(theta) / theta


def _one_minus_cos_over2(theta: float) -> float:
    """(1 − cos θ) / θ²."""
    if theta < _SMALL:
        t2 = theta * theta
        return 0.5 - t2 / 24.0 + t2 * t2 / 720.0
    return (1.0 - np.cos(theta)) / (theta * theta)


def _theta_minus_sin_over3(theta: float) -> float:
    """(θ − sin θ) / θ³."""
    if theta < _SMALL:
        t2 = theta * theta
        return 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0
    return (theta - np.sin(theta)) / (theta**3)


def exp_so3(w: ArrayLike) -> Array:
    """Rotation e^{ŵ} for an exponential coordinate w = ω θ (Rodrigues, MLS eq. 2.14).

    ``e^{ŵ} = I + (sin θ/θ) ŵ + ((1 − cos θ)/θ²) ŵ²`` with θ = ‖w‖.
    """
    w = np.asarray(w, dtype=float)
    theta = float(np.linalg.norm(w))
    W = hat3(w)
    return np.eye(3) + _sin_over(theta) * W + _one_minus_cos_over2(theta) * (W @ W)


def log_so3(R: ArrayLike) -> Array:
    """Exponential coordinates w (‖w‖ ≤ π) with e^{ŵ} = R (MLS Prop. 2.5, the inverse of Rodrigues).

    Near θ = π, where the antisymmetric part vanishes, the axis a is read from
    the symmetric part: R + I = 2 a aᵀ at θ = π.
    """
    R = np.asarray(R, dtype=float)
    cos_t = np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)
    theta = float(np.arccos(cos_t))
    if theta < np.pi - 1e-6:
        # w = θ / (2 sin θ) · vee(R − Rᵀ); θ/(2 sin θ) = 1/(2 sinc θ).
        return vee3(R - R.T) / (2.0 * _sin_over(theta))
    # θ ≈ π: R = I + 2 a aᵀ − 2 I (for θ = π) ⇒ a aᵀ = (R + I)/2 + O(π − θ).
    B = (R + np.eye(3)) / 2.0
    k = int(np.argmax(np.diag(B)))
    axis = B[:, k] / np.sqrt(max(B[k, k], 1e-300))
    axis /= np.linalg.norm(axis)
    # Fix the sign with the antisymmetric part, which is 2 sin θ · â.
    s = vee3(R - R.T)
    if np.dot(s, axis) < 0.0:
        axis = -axis
    # Refine θ with atan2 (accurate near π where arccos is not).
    sin_t = 0.5 * float(np.dot(s, axis))
    theta = float(np.arctan2(sin_t, cos_t))
    return axis * theta


def _left_jacobian_so3(w: Array) -> Array:
    """V(w) = I + ((1 − cos θ)/θ²) ŵ + ((θ − sin θ)/θ³) ŵ² (MLS eq. 2.36, translation part)."""
    theta = float(np.linalg.norm(w))
    W = hat3(w)
    return np.eye(3) + _one_minus_cos_over2(theta) * W + _theta_minus_sin_over3(theta) * (W @ W)


def exp_se3(xi: ArrayLike) -> Array:
    """Rigid motion e^{ξ̂} of a twist ξ = (v, ω) scaled by θ (MLS eq. 2.36).

    For ω ≠ 0 MLS writes it with a unit axis as
    ``[[e^{ω̂θ}, (I − e^{ω̂θ})(ω × v) + ω ωᵀ v θ], [0, 1]]``; the equivalent form
    ``p = V(ωθ) v θ`` used here needs no unit axis and covers ω = 0 (pure translation).
    """
    xi = np.asarray(xi, dtype=float)
    g = np.eye(4)
    g[:3, :3] = exp_so3(xi[3:])
    g[:3, 3] = _left_jacobian_so3(xi[3:]) @ xi[:3]
    return g


def log_se3(g: ArrayLike) -> Array:
    """Twist coordinates ξ with e^{ξ̂} = g (inverse of MLS eq. 2.36).

    ``v = V(w)⁻¹ p`` with ``V⁻¹ = I − ŵ/2 + (1/θ²)(1 − θ sin θ / (2(1 − cos θ))) ŵ²``.
    """
    g = np.asarray(g, dtype=float)
    w = log_so3(g[:3, :3])
    theta = float(np.linalg.norm(w))
    W = hat3(w)
    if theta < _SMALL:
        t2 = theta * theta
        c = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    else:
        c = (1.0 - theta * np.sin(theta) / (2.0 * (1.0 - np.cos(theta)))) / (theta * theta)
    V_inv = np.eye(3) - 0.5 * W + c * (W @ W)
    return np.concatenate([V_inv @ g[:3, 3], w])


def inverse(g: ArrayLike) -> Array:
    """g⁻¹ = [[Rᵀ, −Rᵀ p], [0, 1]] (MLS §2.3)."""
    g = np.asarray(g, dtype=float)
    out = np.eye(4)
    out[:3, :3] = g[:3, :3].T
    out[:3, 3] = -g[:3, :3].T @ g[:3, 3]
    return out


def adjoint(g: ArrayLike) -> Array:
    """Adjoint Ad_g = [[R, p̂ R], [0, R]] mapping twists ξ ↦ g ξ̂ g⁻¹ (MLS eq. 2.58)."""
    g = np.asarray(g, dtype=float)
    R, p = g[:3, :3], g[:3, 3]
    out = np.zeros((6, 6))
    out[:3, :3] = R
    out[:3, 3:] = hat3(p) @ R
    out[3:, 3:] = R
    return out


def ad(xi: ArrayLike) -> Array:
    """Lie bracket matrix ad_ξ = [[ω̂, v̂], [0, ω̂]], so ad_ξ η = [ξ̂, η̂]^∨ (the Lie bracket of se(3), MLS §2.4).

    Its transpose acts on wrenches: −ad_ξᵀ F is the gyroscopic term of the
    Newton–Euler equations in Park, Bobrow & Ploen (1995), eq. 25.
    """
    xi = np.asarray(xi, dtype=float)
    out = np.zeros((6, 6))
    W = hat3(xi[3:])
    out[:3, :3] = W
    out[:3, 3:] = hat3(xi[:3])
    out[3:, 3:] = W
    return out


def revolute_twist(omega: ArrayLike, point: ArrayLike) -> Array:
    """Twist of a revolute joint with unit axis ω through point q: ξ = (−ω × q, ω).

    MLS §2.3; these are the twists of the POE formula (MLS §3.2, seed paper eq. 8).
    """
    omega = np.asarray(omega, dtype=float)
    point = np.asarray(point, dtype=float)
    return np.concatenate([-np.cross(omega, point), omega])


def prismatic_twist(direction: ArrayLike) -> Array:
    """Twist of a prismatic joint sliding along the unit direction v: ξ = (v, 0) (MLS §2.3)."""
    return np.concatenate([np.asarray(direction, dtype=float), np.zeros(3)])


def quat_to_rotation(quat_xyzw: ArrayLike) -> Array:
    """Rotation matrix of a quaternion given in (x, y, z, w) order, normalised first."""
    x, y, z, w = np.asarray(quat_xyzw, dtype=float) / np.linalg.norm(quat_xyzw)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def rotation_to_quat(R: ArrayLike) -> Array:
    """Unit quaternion (x, y, z, w) of a rotation matrix, with w ≥ 0 (Shepperd's method)."""
    R = np.asarray(R, dtype=float)
    tr = np.trace(R)
    if tr > 0.0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [s / 4, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s, (R[2, 1] - R[1, 2]) / s]
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 1] + R[1, 0]) / s, s / 4, (R[1, 2] + R[2, 1]) / s, (R[0, 2] - R[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, s / 4, (R[1, 0] - R[0, 1]) / s]
    quat = np.array(q)
    quat /= np.linalg.norm(quat)
    return -quat if quat[3] < 0 else quat


def rpy_to_rotation(rpy: ArrayLike) -> Array:
    """URDF roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll) (fixed axes x, then y, then z)."""
    r, p, y = np.asarray(rpy, dtype=float)
    return exp_so3([0.0, 0.0, y]) @ exp_so3([0.0, p, 0.0]) @ exp_so3([r, 0.0, 0.0])


def transform(R: ArrayLike, p: ArrayLike) -> Array:
    """Homogeneous 4×4 transform [[R, p], [0, 1]] (MLS eq. 2.19)."""
    g = np.eye(4)
    g[:3, :3] = R
    g[:3, 3] = p
    return g
