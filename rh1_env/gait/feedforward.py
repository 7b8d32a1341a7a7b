"""Contact-consistent inverse dynamics of a reference gait (the feed-forward of the scripted
controller and of the environment's reference player)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

import dynamics as dyn
from dynamics.kinematics import frame_jacobian_world_aligned

from .reference import ReferenceGait

Array = NDArray[np.float64]


def contact_consistent_feedforward(model: dyn.Model, ref: ReferenceGait) -> Array:
    """τ_ff (T, njoints): inverse dynamics of the reference with the floor carrying the robot.

    Solves the base rows of M a + h = Sᵀ τ + Σ J_fᵀ F_f for the contact wrenches (one foot in
    single support; both in double support, shared in proportion to where the reference ZMP
    lies between the soles), then the joint rows for τ (module doc). J_f are the sole
    Jacobians in world-aligned axes, F_f = (force, torque about the sole) in world axes.
    """
    data = model.create_data()
    fl, fr = model.frame_id("l_sole"), model.frame_id("r_sole")
    Jl, Jr = np.zeros((6, model.nv)), np.zeros((6, model.nv))
    out = np.zeros((len(ref), model.njoints))
    for k in range(len(ref)):
        q = ref.q[k]
        # RNEA gives M a + h in one pass; its FK (POE) feeds the Jacobians.
        b = dyn.rnea(model, data, q, ref.v[k], ref.a[k]).copy()
        dyn.forward_kinematics(model, data, q)
        frame_jacobian_world_aligned(model.topology, model.frame_parent, data.oMf, data.oMi, data.joint_twists, fl, Jl)
        frame_jacobian_world_aligned(model.topology, model.frame_parent, data.oMf, data.oMi, data.joint_twists, fr, Jr)
        cl, cr = ref.contact[k]
        if cl and cr:
            pl, pr = ref.left[k, :2], ref.right[k, :2]
            d = pr - pl
            alpha = float(np.clip(np.dot(ref.zmp[k] - pl, d) / max(np.dot(d, d), 1e-12), 0.0, 1.0))
            # The total wrench W (about the left sole, world axes) is shared (1 − α) left, α right;
            # the right share is moved to the right sole: same force, τ_r = τ_l + (p_l − p_r) × f.
            X = np.eye(6)
            X[3:, :3] = dyn.lie.hat3(data.oMf[fl, :3, 3] - data.oMf[fr, :3, 3])
            W = np.linalg.solve((1 - alpha) * Jl[:, :6].T + alpha * Jr[:, :6].T @ X, b[:6])
            out[k] = b[6:] - (1 - alpha) * (Jl[:, 6:].T @ W) - alpha * (Jr[:, 6:].T @ (X @ W))
        else:
            J = Jl if cl else Jr
            out[k] = b[6:] - J[:, 6:].T @ np.linalg.solve(J[:, :6].T, b[:6])
    return out
