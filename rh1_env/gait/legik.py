"""Closed-form leg inverse kinematics and a cheap whole-body COG, for references made every sample.

The Rh-1 leg is Kajita's six-joint leg (Kajita, Hirukawa, Harada, Yokoi, *Introduction to
Humanoid Robotics*, Springer 2014, §2.5.1, ``IK_leg``): hip yaw (z), roll (x) and pitch (y)
axes meeting at the hip point, a knee pitch, and ankle pitch and roll axes meeting at the ankle
point; thigh A and shank B along −z at home. With the hip point p₁ and pelvis rotation R₁, the
ankle point p₇ and foot rotation R₇, r = R₇ᵀ (p₁ − p₇) and C = |r|:

    q_knee  = acos((C² − A² − B²) / 2AB)                       (law of cosines)
    q_ankle_roll  = atan2(r_y, r_z)  (wrapped to ±π/2)
    q_ankle_pitch = −atan2(r_x, sign(r_z) √(r_y² + r_z²)) − asin(A sin(π − q_knee) / C)
    R = R₁ᵀ R₇ R_x(−q_ankle_roll) R_y(−q_ankle_pitch − q_knee)
    q_hip_yaw = atan2(−R₀₁, R₁₁),  q_hip_roll = atan2(R₂₁, −R₀₁ sin q_yaw + R₁₁ cos q_yaw),
    q_hip_pitch = atan2(−R₂₀, R₂₂).

:class:`LegGeometry` reads A, B, the hip points and the sole offset from the model and checks
that the URDF really has this structure (it raises otherwise). The whole-body COG of a pose
whose arms and waist are held is the upper body's constant first moment (pelvis frame) plus the
twelve leg bodies, found by the leg chains' product of exponentials (seed paper eq. 8) — about
a tenth of a full forward-kinematics pass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

import dynamics as dyn
from dynamics.model import KIN_AXIS, KIN_H, KIN_MASS, KIN_POS, KIN_ROT

Array = NDArray[np.float64]
LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll")
_AXES = (2, 0, 1, 1, 1, 0)  # z, x, y, y, y, x


@dataclass(frozen=True)
class LegGeometry:
    """What the closed-form IK and the cheap COG need of the model (module doc).

    ``hip`` (2, 3): hip points in the pelvis frame (left, right); ``thigh``, ``shank``: A and B;
    ``sole`` (3,): the sole frame's origin in the ankle-roll body frame (its rotation is 1);
    ``bodies`` (2, 6) and ``joints`` (2, 6): each leg's bodies and joint indices, hip yaw first;
    ``upper_mass``, ``upper_moment`` (3,): mass and first moment Σ mᵢ cᵢ of every other body in
    the pelvis frame with their joints at ``q_upper``; ``kin`` (12, 7): per leg body, its home
    rotation-free offset in the parent (3), axis (3) and mass (1); ``com_local`` (12, 3): COGs
    in the body frames; ``total_mass``.
    """

    hip: Array
    thigh: float
    shank: float
    sole: Array
    bodies: NDArray[np.int64]
    joints: NDArray[np.int64]
    upper_mass: float
    upper_moment: Array
    kin: Array
    com_local: Array
    total_mass: float

    @classmethod
    def from_model(cls, model: dyn.Model, q_upper: Array | None = None) -> LegGeometry:
        """Read the legs of ``model``; ``q_upper`` (njoints,) holds the non-leg joints (default 0).

        Raises ``ValueError`` naming the joint whose axis or offset does not fit Kajita's leg."""
        bk = model.body_kin
        joints = np.array([[model.joint_id(f"{s}_{j}") for j in LEG_JOINTS] for s in "lr"])
        bodies = joints + 1
        hip = np.zeros((2, 3))
        kin = np.zeros((12, 7))
        com_local = np.zeros((12, 3))
        lengths = []
        for s in range(2):
            for j in range(6):
                b = bodies[s, j]
                name = model.joint_names[joints[s, j]]
                R = bk[b, KIN_ROT : KIN_ROT + 9].reshape(3, 3)
                axis = bk[b, KIN_AXIS : KIN_AXIS + 6]
                pos = bk[b, KIN_POS : KIN_POS + 3]
                want = np.zeros(3)
                want[_AXES[j]] = 1.0
                if not (np.allclose(R, np.eye(3)) and np.allclose(axis[:3], 0.0) and np.allclose(axis[3:], want)):
                    raise ValueError(
                        f"{name}: not Kajita's leg (home rotation 1, axis {want} through the joint origin)"
                    )
                if j > 0 and model.parent[b] != bodies[s, j - 1]:
                    raise ValueError(f"{name}: the leg joints must form one chain, hip yaw to ankle roll")
                if j == 0:
                    if model.parent[b] != 0:
                        raise ValueError(f"{name}: the hip yaw must hang from the pelvis")
                    hip[s] = pos
                elif j in (3, 4):
                    if not (np.allclose(pos[:2], 0.0) and pos[2] < 0.0):
                        raise ValueError(f"{name}: the thigh and shank must lie along −z at home")
                    lengths.append(-pos[2])
                elif not np.allclose(pos, 0.0):
                    raise ValueError(f"{name}: hip (or ankle) axes must meet in one point")
                row = 6 * s + j
                kin[row, 0:3] = pos
                kin[row, 3:6] = axis[3:]
                kin[row, 6] = bk[b, KIN_MASS]
                m = bk[b, KIN_MASS]
                com_local[row] = bk[b, KIN_H : KIN_H + 3] / m if m > 0 else 0.0
        thigh, shank = lengths[0], lengths[1]
        if not np.allclose(lengths, [thigh, shank, thigh, shank]):
            raise ValueError("the two legs must have the same thigh and shank lengths")
        soles = []
        for s, frame in enumerate(("l_sole", "r_sole")):
            fid = model.frame_id(frame)
            if model.frame_parent[fid] != bodies[s, 5]:
                raise ValueError(f"{frame} must be fixed to the ankle-roll body")
            P = model.frame_placement[fid]
            if not np.allclose(P[:3, :3], np.eye(3)):
                raise ValueError(f"{frame} must be aligned with the ankle-roll body")
            soles.append(P[:3, 3].copy())
        if not np.allclose(soles[0], soles[1]):
            raise ValueError("the two soles must sit at the same place in their feet")
        # upper body: every body that is not a leg body, pelvis frame = world at the origin
        q = model.neutral_configuration()
        if q_upper is not None:
            q[7:] = q_upper
        q[7 + joints.ravel()] = 0.0
        data = model.create_data()
        dyn.forward_kinematics(model, data, q)
        leg = set(bodies.ravel().tolist())
        mass, moment = 0.0, np.zeros(3)
        for b in range(model.nbodies):
            if b in leg:
                continue
            m = bk[b, KIN_MASS]
            mass += m
            moment += data.oMi[b, :3, :3] @ bk[b, KIN_H : KIN_H + 3] + m * data.oMi[b, :3, 3]
        return cls(
            hip,
            float(thigh),
            float(shank),
            soles[0],
            bodies,
            joints,
            float(mass),
            moment,
            kin,
            com_local,
            float(model.total_mass),
        )

    def packed(self) -> Array:
        """The geometry as one flat float64 array for the kernels (``_G_*`` offsets)."""
        out = np.zeros(_G_SIZE)
        out[_G_HIP : _G_HIP + 6] = self.hip.ravel()
        out[_G_A], out[_G_B] = self.thigh, self.shank
        out[_G_SOLE : _G_SOLE + 3] = self.sole
        out[_G_UM] = self.upper_mass
        out[_G_UH : _G_UH + 3] = self.upper_moment
        out[_G_KIN : _G_KIN + 84] = self.kin.ravel()
        out[_G_CL : _G_CL + 36] = self.com_local.ravel()
        out[_G_M] = self.total_mass
        return out


_G_HIP, _G_A, _G_B, _G_SOLE, _G_UM, _G_UH, _G_KIN, _G_CL, _G_M = 0, 6, 7, 8, 11, 12, 15, 99, 135
_G_SIZE = 136


@njit(cache=True)
def _rot_axis(R: np.ndarray, axis: int, angle: float, out: np.ndarray) -> None:
    """out = R · Rot(e_axis, angle) (3 × 3), for axis 0 (x), 1 (y) or 2 (z)."""
    c, s = math.cos(angle), math.sin(angle)
    a, b = (1, 2) if axis == 0 else ((2, 0) if axis == 1 else (0, 1))
    for r in range(3):
        ra, rb = R[r, a], R[r, b]
        out[r, axis] = R[r, axis]
        out[r, a] = c * ra + s * rb
        out[r, b] = -s * ra + c * rb


@njit(cache=True)
def leg_ik(
    geo: np.ndarray,
    side: int,
    p_pelvis: np.ndarray,
    R_pelvis: np.ndarray,
    p_sole: np.ndarray,
    R_foot: np.ndarray,
    out: np.ndarray,
    o: int,
    work: np.ndarray,
) -> bool:
    """Kajita's closed-form leg IK (module doc): out[o:o+6] = hip yaw … ankle roll of leg ``side``
    (0 left, 1 right) that put its sole frame at (p_sole, R_foot) under the pelvis at
    (p_pelvis, R_pelvis). Returns False when the sole is out of reach (the knee then straight).
    ``work``: scratch (≥ 2, 3, 3)."""
    A, B = geo[_G_A], geo[_G_B]
    # hip point p1 and ankle point p7 in the world; r = R7ᵀ (p1 − p7)
    d0 = d1 = d2 = 0.0
    for k in range(3):
        hk = (
            p_pelvis[k]
            + R_pelvis[k, 0] * geo[_G_HIP + 3 * side]
            + R_pelvis[k, 1] * geo[_G_HIP + 3 * side + 1]
            + R_pelvis[k, 2] * geo[_G_HIP + 3 * side + 2]
        )
        ak = p_sole[k] - (
            R_foot[k, 0] * geo[_G_SOLE] + R_foot[k, 1] * geo[_G_SOLE + 1] + R_foot[k, 2] * geo[_G_SOLE + 2]
        )
        if k == 0:
            d0 = hk - ak
        elif k == 1:
            d1 = hk - ak
        else:
            d2 = hk - ak
    rx = R_foot[0, 0] * d0 + R_foot[1, 0] * d1 + R_foot[2, 0] * d2
    ry = R_foot[0, 1] * d0 + R_foot[1, 1] * d1 + R_foot[2, 1] * d2
    rz = R_foot[0, 2] * d0 + R_foot[1, 2] * d1 + R_foot[2, 2] * d2
    C = math.sqrt(rx * rx + ry * ry + rz * rz)
    c5 = (C * C - A * A - B * B) / (2.0 * A * B)
    ok = True
    if c5 >= 1.0:
        knee = 0.0
        ok = False
    elif c5 <= -1.0:
        knee = math.pi
        ok = False
    else:
        knee = math.acos(c5)
    alpha = math.asin(min(1.0, A * math.sin(math.pi - knee) / C))
    roll = math.atan2(ry, rz)
    if roll > 0.5 * math.pi:
        roll -= math.pi
    elif roll < -0.5 * math.pi:
        roll += math.pi
    sgn = 1.0 if rz >= 0.0 else -1.0
    pitch = -math.atan2(rx, sgn * math.sqrt(ry * ry + rz * rz)) - alpha
    # R = R1ᵀ R7 Rx(−roll) Ry(−pitch − knee)
    M = work[0]
    T = work[1]
    for r in range(3):
        for c in range(3):
            M[r, c] = R_pelvis[0, r] * R_foot[0, c] + R_pelvis[1, r] * R_foot[1, c] + R_pelvis[2, r] * R_foot[2, c]
    _rot_axis(M, 0, -roll, T)
    _rot_axis(T, 1, -pitch - knee, M)
    yaw = math.atan2(-M[0, 1], M[1, 1])
    cz, sz = math.cos(yaw), math.sin(yaw)
    out[o] = yaw
    out[o + 1] = math.atan2(M[2, 1], -M[0, 1] * sz + M[1, 1] * cz)
    out[o + 2] = math.atan2(-M[2, 0], M[2, 2])
    out[o + 3] = knee
    out[o + 4] = pitch
    out[o + 5] = roll
    return ok


@njit(cache=True)
def legs_com(
    geo: np.ndarray, p_pelvis: np.ndarray, R_pelvis: np.ndarray, qlegs: np.ndarray, out: np.ndarray, work: np.ndarray
) -> None:
    """Whole-body COG (3,) with the pelvis at (p, R), the legs at qlegs (12: left then right, hip yaw
    first) and the rest of the body held (module doc): Σ mᵢ cᵢ / M. ``work``: scratch (≥ 3, 3, 3)."""
    Rc = work[0]
    Rn = work[1]
    pc = work[2, 0]
    um = geo[_G_UM]
    acc0 = um * p_pelvis[0]
    acc1 = um * p_pelvis[1]
    acc2 = um * p_pelvis[2]
    for k in range(3):
        h = R_pelvis[k, 0] * geo[_G_UH] + R_pelvis[k, 1] * geo[_G_UH + 1] + R_pelvis[k, 2] * geo[_G_UH + 2]
        if k == 0:
            acc0 += h
        elif k == 1:
            acc1 += h
        else:
            acc2 += h
    for s in range(2):
        for r in range(3):
            pc[r] = p_pelvis[r]
            for c in range(3):
                Rc[r, c] = R_pelvis[r, c]
        for j in range(6):
            row = 6 * s + j
            kb = _G_KIN + 7 * row
            ox, oy, oz = geo[kb], geo[kb + 1], geo[kb + 2]
            for r in range(3):
                pc[r] += Rc[r, 0] * ox + Rc[r, 1] * oy + Rc[r, 2] * oz
            ax = 0 if geo[kb + 3] != 0.0 else (1 if geo[kb + 4] != 0.0 else 2)
            _rot_axis(Rc, ax, qlegs[row], Rn)
            for r in range(3):
                for c in range(3):
                    Rc[r, c] = Rn[r, c]
            m = geo[kb + 6]
            cb = _G_CL + 3 * row
            cx, cy, cz = geo[cb], geo[cb + 1], geo[cb + 2]
            acc0 += m * (pc[0] + Rc[0, 0] * cx + Rc[0, 1] * cy + Rc[0, 2] * cz)
            acc1 += m * (pc[1] + Rc[1, 0] * cx + Rc[1, 1] * cy + Rc[1, 2] * cz)
            acc2 += m * (pc[2] + Rc[2, 0] * cx + Rc[2, 1] * cy + Rc[2, 2] * cz)
    M = geo[_G_M]
    out[0] = acc0 / M
    out[1] = acc1 / M
    out[2] = acc2 / M


def solve_legs(geo: LegGeometry, p_pelvis: Array, R_pelvis: Array, sole_poses: Array) -> tuple[Array, bool]:
    """Python entry for tests: both legs' angles (12,) for soles (2, 4, 4) (left, right) under the pelvis."""
    g = geo.packed()
    out = np.zeros(12)
    work = np.zeros((3, 3, 3))
    ok = True
    for s in range(2):
        T = np.ascontiguousarray(sole_poses[s], dtype=float)
        ok &= leg_ik(
            g,
            s,
            np.ascontiguousarray(p_pelvis, dtype=float),
            np.ascontiguousarray(R_pelvis, dtype=float),
            np.ascontiguousarray(T[:3, 3]),
            np.ascontiguousarray(T[:3, :3]),
            out,
            6 * s,
            work,
        )
    return out, bool(ok)


__all__ = ["LEG_JOINTS", "LegGeometry", "leg_ik", "legs_com", "solve_legs"]
