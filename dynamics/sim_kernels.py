"""The simulator's compiled kernels: one substep as MuJoCo's staged pipeline, the step loops over
substeps and robots, and the measurement pass (numba ``njit(cache=True)``, contiguous float64 arrays).

    positions & velocities (ABA pass 1)  →  world poses  →  contact forces (paper §IV-B)
    →  push wrench  →  joint torques (feed-forward + PD, clamped at the URDF effort)
    →  accelerations (ABA passes 2–3)  →  integration on SE(3) (Euler or RK4)

These are the scalar kernels (one robot per loop iteration; RK4, ``simd=False`` and the reports);
the Euler lane kernels generated for a model are :mod:`dynamics.lanes`. The Python API that owns the
arrays is :mod:`dynamics.simulator`, which re-exports every name here.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from ._spatial import FASTMATH, W_P, W_V, child_velocity, joint_transform
from .aba import aba_pass1, aba_pass23
from .contact import FP_HEIGHT, FP_KT, point_force
from .integrators import dexpinv_into, integrate_into
from .model import KIN_H, KIN_MASS
from .rnea import base_transform

Array = NDArray[np.float64]

INTEGRATORS = {"euler": 0, "rk4": 1}

# Layout of BatchSimulator.measurements (per robot).
MEAS_COM = 0  # 3
MEAS_ZMP = 3  # 3
MEAS_FZ = 6  # 1: Σ f_z
MEAS_FEET = 7  # 3 per foot: total floor force, then 4 per foot: sole (x, y, z, yaw)

SIM_OK = 0
SIM_SINGULAR = 5
SIM_DIVERGED = 6

# Columns of the per-joint parameter array.
JP_EFFORT = 0
JP_DAMPING = 1
JP_KP = 2
JP_KD = 3
JP_LOWER = 4
JP_UPPER = 5
JP_KLIM = 6  # joint-limit spring, N·m/rad
JP_DLIM = 7  # joint-limit damper, N·m·s/rad
JP_COLS = 8


# ---------------------------------------------------------------------------
# Compiled pipeline


@njit(cache=True, fastmath=FASTMATH)
def world_poses(topology: np.ndarray, work: np.ndarray, world: np.ndarray) -> None:
    """World pose of every body, world[i] = [R (9, row-major), p (3)], from the local T_{λ,i}."""
    for k in range(12):
        world[0, k] = work[0, k]
    for i in range(1, topology.shape[0]):
        lam = topology[i, 0]
        Rl = world[lam]
        li = work[i]
        out = world[i]
        for r in range(3):
            a0, a1, a2 = Rl[3 * r], Rl[3 * r + 1], Rl[3 * r + 2]
            out[3 * r] = a0 * li[0] + a1 * li[3] + a2 * li[6]
            out[3 * r + 1] = a0 * li[1] + a1 * li[4] + a2 * li[7]
            out[3 * r + 2] = a0 * li[2] + a1 * li[5] + a2 * li[8]
            out[9 + r] = Rl[9 + r] + a0 * li[W_P] + a1 * li[W_P + 1] + a2 * li[W_P + 2]


@njit(cache=True, fastmath=FASTMATH)
def contact_wrenches(
    groups: np.ndarray,
    group_sphere: np.ndarray,
    cp_local: np.ndarray,
    floor: np.ndarray,
    world: np.ndarray,
    work: np.ndarray,
    contact: np.ndarray,
    update: bool,
    fext: np.ndarray,
    cforce: np.ndarray,
) -> None:
    """Floor forces at every contact sphere (world, into cforce) and their body wrenches (into fext).

    ``groups[g] = (body, first point, end)``; ``group_sphere[g] = (centre (3), radius)`` bounds
    the group's spheres, so a body well above the floor costs one test. ``cp_local[k] =
    (centre (3), radius)``; a sphere touches the floor at its lowest point. ``contact`` is
    the state's tail [anchors (2 nc) | touching (nc)]; with ``update`` the anchors and
    flags move on (touch-down, lift-off, slip).
    """
    nc = cp_local.shape[0]
    h = floor[FP_HEIGHT]
    for g in range(groups.shape[0]):
        b = groups[g, 0]
        R = world[b]
        gs = group_sphere[g]
        cz = R[6] * gs[0] + R[7] * gs[1] + R[8] * gs[2] + R[11]
        if cz - gs[3] > h:
            for c in range(groups[g, 1], groups[g, 2]):
                cforce[c, 0] = 0.0
                cforce[c, 1] = 0.0
                cforce[c, 2] = 0.0
                if update:
                    contact[2 * nc + c] = 0.0
            continue
        V = work[b]
        wx, wy, wz = V[W_V + 3], V[W_V + 4], V[W_V + 5]
        fe = fext[b]
        for c in range(groups[g, 1], groups[g, 2]):
            rho = cp_local[c, 3]
            # lowest point of the sphere, in the body frame: centre − ρ Rᵀ e_z
            rx = cp_local[c, 0] - rho * R[6]
            ry = cp_local[c, 1] - rho * R[7]
            rz = cp_local[c, 2] - rho * R[8]
            pz = R[6] * rx + R[7] * ry + R[8] * rz + R[11]
            if pz >= h:
                cforce[c, 0] = 0.0
                cforce[c, 1] = 0.0
                cforce[c, 2] = 0.0
                if update:
                    contact[2 * nc + c] = 0.0
                continue
            px = R[0] * rx + R[1] * ry + R[2] * rz + R[9]
            py = R[3] * rx + R[4] * ry + R[5] * rz + R[10]
            bx = V[W_V] + wy * rz - wz * ry
            by = V[W_V + 1] + wz * rx - wx * rz
            bz = V[W_V + 2] + wx * ry - wy * rx
            vx = R[0] * bx + R[1] * by + R[2] * bz
            vy = R[3] * bx + R[4] * by + R[5] * bz
            vz = R[6] * bx + R[7] * by + R[8] * bz
            fx, fy, fz, slip = point_force(
                floor, px, py, pz, vx, vy, vz, contact[2 * c], contact[2 * c + 1], contact[2 * nc + c]
            )
            if update:
                if fz > 0.0:
                    if contact[2 * nc + c] < 0.5:
                        contact[2 * c] = px
                        contact[2 * c + 1] = py
                        contact[2 * nc + c] = 1.0
                    elif slip:
                        contact[2 * c] = px + fx / floor[FP_KT]
                        contact[2 * c + 1] = py + fy / floor[FP_KT]
                else:
                    contact[2 * nc + c] = 0.0
            cforce[c, 0] = fx
            cforce[c, 1] = fy
            cforce[c, 2] = fz
            # Body-frame wrench about the body origin: f_b = Rᵀ f, τ_b = r × f_b.
            gx = R[0] * fx + R[3] * fy + R[6] * fz
            gy = R[1] * fx + R[4] * fy + R[7] * fz
            gz = R[2] * fx + R[5] * fy + R[8] * fz
            fe[0] += gx
            fe[1] += gy
            fe[2] += gz
            fe[3] += ry * gz - rz * gy
            fe[4] += rz * gx - rx * gz
            fe[5] += rx * gy - ry * gx


@njit(cache=True, fastmath=FASTMATH)
def push_wrenches(body_kin: np.ndarray, world: np.ndarray, push: np.ndarray, fext: np.ndarray) -> None:
    """Add push[i] = (force, torque), world frame, applied at body i's COG, as body wrenches."""
    for i in range(push.shape[0]):
        fx, fy, fz = push[i, 0], push[i, 1], push[i, 2]
        tx, ty, tz = push[i, 3], push[i, 4], push[i, 5]
        if fx == 0.0 and fy == 0.0 and fz == 0.0 and tx == 0.0 and ty == 0.0 and tz == 0.0:
            continue
        R = world[i]
        m = body_kin[i, KIN_MASS]
        cx = body_kin[i, KIN_H] / m if m > 0.0 else 0.0
        cy = body_kin[i, KIN_H + 1] / m if m > 0.0 else 0.0
        cz = body_kin[i, KIN_H + 2] / m if m > 0.0 else 0.0
        gx = R[0] * fx + R[3] * fy + R[6] * fz
        gy = R[1] * fx + R[4] * fy + R[7] * fz
        gz = R[2] * fx + R[5] * fy + R[8] * fz
        fext[i, 0] += gx
        fext[i, 1] += gy
        fext[i, 2] += gz
        fext[i, 3] += R[0] * tx + R[3] * ty + R[6] * tz + cy * gz - cz * gy
        fext[i, 4] += R[1] * tx + R[4] * ty + R[7] * tz + cz * gx - cx * gz
        fext[i, 5] += R[2] * tx + R[5] * ty + R[8] * tz + cx * gy - cy * gx


@njit(cache=True, fastmath=FASTMATH)
def joint_torques(
    jparams: np.ndarray,
    tau_ff: np.ndarray,
    q_target: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    implicit_dt: float,
    tau: np.ndarray,
    armature: np.ndarray,
    applied: np.ndarray,
) -> None:
    """τ_j = clamp(τ_ff + k_p (q* − q) − k_d θ̇, ±effort) − damping θ̇ + τ_limit (into tau[6:]).

    τ_limit is a one-sided spring-damper beyond the URDF position limits (the joint's
    mechanical stop): −k_lim (θ − θ_max) − d_lim θ̇ above θ_max, likewise below θ_min.
    With ``implicit_dt`` > 0, armature[j + 1] = h (k_d + damping [+ d_lim]) makes the ABA
    take the damping implicitly (k_d only while the motor is not saturated).
    """
    for k in range(6):
        tau[k] = 0.0
    armature[0] = 0.0
    for j in range(jparams.shape[0]):
        qd = v[6 + j]
        kd = jparams[j, JP_KD]
        u = tau_ff[j] + jparams[j, JP_KP] * (q_target[j] - q[7 + j]) - kd * qd
        lim = jparams[j, JP_EFFORT]
        if u > lim:
            u = lim
            kd = 0.0
        elif u < -lim:
            u = -lim
            kd = 0.0
        applied[j] = u
        d = kd + jparams[j, JP_DAMPING]
        t = u - jparams[j, JP_DAMPING] * qd
        th = q[7 + j]
        if th > jparams[j, JP_UPPER]:
            t -= jparams[j, JP_KLIM] * (th - jparams[j, JP_UPPER]) + jparams[j, JP_DLIM] * qd
            d += jparams[j, JP_DLIM]
        elif th < jparams[j, JP_LOWER]:
            t -= jparams[j, JP_KLIM] * (th - jparams[j, JP_LOWER]) + jparams[j, JP_DLIM] * qd
            d += jparams[j, JP_DLIM]
        tau[6 + j] = t
        armature[j + 1] = implicit_dt * d


@njit(cache=True, fastmath=FASTMATH)
def _acceleration(
    r,
    topology,
    body_kin,
    gravity,
    groups,
    group_sphere,
    cp_local,
    floor,
    jparams,
    q,
    v,
    update,
    implicit_dt,
    tau_ff,
    q_target,
    push,
    pushing,
    states,
    work,
    ab,
    scratch,
    world,
    fext,
    tau,
    armature,
    applied,
    cforce,
    nq,
    nv,
    qdd,
):
    """a(q, v) for robot r with contact, push and joint torques; returns the ABA status."""
    aba_pass1(topology, body_kin, q, v, work[r], ab[r])
    world_poses(topology, work[r], world[r])
    fe = fext[r]
    for i in range(fe.shape[0]):
        for k in range(6):
            fe[i, k] = 0.0
    contact_wrenches(
        groups, group_sphere, cp_local, floor, world[r], work[r], states[r, nq + nv :], update, fe, cforce[r]
    )
    if pushing:
        push_wrenches(body_kin, world[r], push[r], fe)
    joint_torques(jparams, tau_ff[r], q_target[r], q, v, implicit_dt, tau[r], armature[r], applied[r])
    return aba_pass23(topology, body_kin, gravity, tau[r], fe, armature[r], work[r], ab[r], scratch[r], qdd)


@njit(cache=True, fastmath=FASTMATH)
def _healthy(q: np.ndarray, v: np.ndarray, max_speed: float) -> bool:
    for k in range(q.shape[0]):
        if not math.isfinite(q[k]) or abs(q[k]) > 1e6:
            return False
    for k in range(v.shape[0]):
        if not math.isfinite(v[k]) or abs(v[k]) > max_speed:
            return False
    return True


@njit(cache=True, fastmath=FASTMATH)
def measure(body_kin, groups, cp_local, cp_foot, foot_frames, world, cforce, out):
    """Measurements at the reported state into out (``MEAS_*`` layout): whole-body COG; ZMP as the
    centre of pressure Σ f_z p / Σ f_z over the contact spheres' lowest points (paper §V, Fig. 9);
    Σ f_z; the total floor force on each foot; each sole frame's pose (x, y, z, yaw)."""
    nb = body_kin.shape[0]
    mt = 0.0
    cx = cy = cz = 0.0
    for b in range(nb):
        m = body_kin[b, KIN_MASS]
        if m <= 0.0:
            continue
        R = world[b]
        hx, hy, hz = body_kin[b, KIN_H], body_kin[b, KIN_H + 1], body_kin[b, KIN_H + 2]
        cx += R[0] * hx + R[1] * hy + R[2] * hz + m * R[9]
        cy += R[3] * hx + R[4] * hy + R[5] * hz + m * R[10]
        cz += R[6] * hx + R[7] * hy + R[8] * hz + m * R[11]
        mt += m
    out[0] = cx / mt
    out[1] = cy / mt
    out[2] = cz / mt
    nf = foot_frames.shape[0]
    for k in range(3 * nf):
        out[MEAS_FEET + k] = 0.0
    fzs = 0.0
    zx = zy = zz = 0.0
    for g in range(groups.shape[0]):
        b = groups[g, 0]
        R = world[b]
        for c in range(groups[g, 1], groups[g, 2]):
            fz = cforce[c, 2]
            if fz <= 0.0:
                continue
            rho = cp_local[c, 3]
            rx = cp_local[c, 0] - rho * R[6]
            ry = cp_local[c, 1] - rho * R[7]
            rz = cp_local[c, 2] - rho * R[8]
            zx += fz * (R[0] * rx + R[1] * ry + R[2] * rz + R[9])
            zy += fz * (R[3] * rx + R[4] * ry + R[5] * rz + R[10])
            zz += fz * (R[6] * rx + R[7] * ry + R[8] * rz + R[11])
            fzs += fz
            f = cp_foot[c]
            if f >= 0:
                for k in range(3):
                    out[MEAS_FEET + 3 * f + k] += cforce[c, k]
    out[MEAS_FZ] = fzs
    if fzs > 0.0:
        out[3] = zx / fzs
        out[4] = zy / fzs
        out[5] = zz / fzs
    else:
        out[3] = out[4] = out[5] = 0.0
    o = MEAS_FEET + 3 * nf
    for f in range(nf):
        b = int(foot_frames[f, 0])
        R = world[b]
        T = foot_frames[f]
        for r in range(3):
            out[o + 4 * f + r] = R[3 * r] * T[10] + R[3 * r + 1] * T[11] + R[3 * r + 2] * T[12] + R[9 + r]
        # yaw of the sole frame: R_body · R_frame, first column
        c0 = R[0] * T[1] + R[1] * T[4] + R[2] * T[7]
        c1 = R[3] * T[1] + R[4] * T[4] + R[5] * T[7]
        out[o + 4 * f + 3] = math.atan2(c1, c0)


@njit(cache=True, fastmath=FASTMATH)
def simulate_robot(
    r,
    topology,
    body_kin,
    gravity,
    groups,
    group_sphere,
    cp_local,
    floor,
    jparams,
    integrator,
    dt,
    n_sub,
    max_speed,
    states,
    tau_seq,
    target_seq,
    push,
    push_time,
    sim_time,
    work,
    ab,
    scratch,
    world,
    fext,
    tau,
    armature,
    applied,
    cforce,
    kbuf,
    qbuf,
    status,
    cp_foot,
    foot_frames,
    meas,
):
    """n_sub substeps of robot r (the whole pipeline, module doc); status[r] says how it ended."""
    nq = 7 + jparams.shape[0]
    nv = nq - 1
    K = kbuf[r]
    Q = qbuf[r]
    state = states[r]
    q0 = state[:nq]
    v0 = state[nq : nq + nv]
    status[r] = SIM_OK
    chunks = tau_seq.shape[0]
    euler = integrator == 0
    for sub in range(n_sub):
        pushing = push_time[r] > 0.0
        chunk = sub * chunks // n_sub
        tau_ff = tau_seq[chunk]
        q_target = target_seq[chunk]
        if euler:
            st = _acceleration(
                r,
                topology,
                body_kin,
                gravity,
                groups,
                group_sphere,
                cp_local,
                floor,
                jparams,
                q0,
                v0,
                euler,  # update the anchors (True here), a bool like RK4's s == 0: one compiled _acceleration
                dt,
                tau_ff,
                q_target,
                push,
                pushing,
                states,
                work,
                ab,
                scratch,
                world,
                fext,
                tau,
                armature,
                applied,
                cforce,
                nq,
                nv,
                K[4],
            )
            if st != 0:
                status[r] = SIM_SINGULAR
                return
            for k in range(nv):
                K[10, k] = v0[k] + dt * K[4, k]
            integrate_into(q0, K[10], dt, Q[1])
        else:
            # RKMK 4: stage s has ψ = c_s h dψ_{s−1}, v_s = v0 + c_s h dv_{s−1}.
            for s in range(4):
                if s == 0:
                    for k in range(nv):
                        K[9, k] = v0[k]
                        K[0, k] = v0[k]
                    for k in range(nq):
                        Q[0, k] = q0[k]
                else:
                    c = dt if s == 3 else 0.5 * dt
                    for k in range(nv):
                        K[8, k] = c * K[s - 1, k]
                        K[9, k] = v0[k] + c * K[4 + s - 1, k]
                    integrate_into(q0, K[8], 1.0, Q[0])
                    dexpinv_into(K[8], K[9], K[s])
                st = _acceleration(
                    r,
                    topology,
                    body_kin,
                    gravity,
                    groups,
                    group_sphere,
                    cp_local,
                    floor,
                    jparams,
                    Q[0],
                    K[9],
                    s == 0,
                    0.0,
                    tau_ff,
                    q_target,
                    push,
                    pushing,
                    states,
                    work,
                    ab,
                    scratch,
                    world,
                    fext,
                    tau,
                    armature,
                    applied,
                    cforce,
                    nq,
                    nv,
                    K[4 + s],
                )
                if st != 0:
                    status[r] = SIM_SINGULAR
                    return
            for k in range(nv):
                K[8, k] = dt / 6.0 * (K[0, k] + 2.0 * K[1, k] + 2.0 * K[2, k] + K[3, k])
                K[10, k] = v0[k] + dt / 6.0 * (K[4, k] + 2.0 * K[5, k] + 2.0 * K[6, k] + K[7, k])
            integrate_into(q0, K[8], 1.0, Q[1])
        if not _healthy(Q[1], K[10], max_speed):
            status[r] = SIM_DIVERGED
            return
        for k in range(nq):
            q0[k] = Q[1, k]
        for k in range(nv):
            v0[k] = K[10, k]
        if pushing:
            push_time[r] -= dt
        sim_time[r] += dt
    report_robot(
        r,
        topology,
        body_kin,
        groups,
        group_sphere,
        cp_local,
        floor,
        states,
        work,
        world,
        fext,
        cforce,
        cp_foot,
        foot_frames,
        meas,
    )


@njit(cache=True, fastmath=FASTMATH)
def velocity_pass(topology, body_kin, q, v, work):
    """T_{λ,i} (PBP eq. 2) and V_i (PBP eq. 22) of every body: ABA pass 1 without the inertias."""
    base_transform(q, work)
    for k in range(6):
        work[0, W_V + k] = v[k]
    for i in range(1, topology.shape[0]):
        joint_transform(topology, body_kin, q, i, work)
        child_velocity(topology, body_kin, v, i, work)


@njit(cache=True, fastmath=FASTMATH)
def report_robot(
    r,
    topology,
    body_kin,
    groups,
    group_sphere,
    cp_local,
    floor,
    states,
    work,
    world,
    fext,
    cforce,
    cp_foot,
    foot_frames,
    meas,
):
    """Contact forces and measurements of robot r at its current state (anchors untouched)."""
    nq = 7 + topology.shape[0] - 1
    nv = nq - 1
    q0 = states[r, :nq]
    v0 = states[r, nq : nq + nv]
    velocity_pass(topology, body_kin, q0, v0, work[r])
    world_poses(topology, work[r], world[r])
    fe = fext[r]
    for i in range(fe.shape[0]):
        for k in range(6):
            fe[i, k] = 0.0
    contact_wrenches(
        groups, group_sphere, cp_local, floor, world[r], work[r], states[r, nq + nv :], False, fe, cforce[r]
    )
    measure(body_kin, groups, cp_local, cp_foot, foot_frames, world[r], cforce[r], meas[r])


@njit(cache=True, fastmath=FASTMATH, parallel=True)
def report_all(
    topology,
    body_kin,
    groups,
    group_sphere,
    cp_local,
    floor,
    states,
    work,
    world,
    fext,
    cforce,
    cp_foot,
    foot_frames,
    meas,
):
    """:func:`report_robot` for every robot (after the lane kernels' substeps)."""
    for r in prange(states.shape[0]):
        report_robot(
            np.int64(r),  # prange's index is uint64: cast, so that report_robot has one compiled signature
            topology,
            body_kin,
            groups,
            group_sphere,
            cp_local,
            floor,
            states,
            work,
            world,
            fext,
            cforce,
            cp_foot,
            foot_frames,
            meas,
        )


@njit(cache=True, fastmath=FASTMATH)
def simulate_serial(
    topology,
    body_kin,
    gravity,
    groups,
    group_sphere,
    cp_local,
    floor,
    jparams,
    integrator,
    dt,
    n_sub,
    max_speed,
    states,
    tau_seq,
    target_seq,
    push,
    push_time,
    sim_time,
    work,
    ab,
    scratch,
    world,
    fext,
    tau,
    armature,
    applied,
    cforce,
    kbuf,
    qbuf,
    status,
    cp_foot,
    foot_frames,
    meas,
):
    for r in range(states.shape[0]):
        simulate_robot(
            r,
            topology,
            body_kin,
            gravity,
            groups,
            group_sphere,
            cp_local,
            floor,
            jparams,
            integrator,
            dt,
            n_sub,
            max_speed,
            states,
            tau_seq,
            target_seq,
            push,
            push_time,
            sim_time,
            work,
            ab,
            scratch,
            world,
            fext,
            tau,
            armature,
            applied,
            cforce,
            kbuf,
            qbuf,
            status,
            cp_foot,
            foot_frames,
            meas,
        )


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def simulate_parallel(
    topology,
    body_kin,
    gravity,
    groups,
    group_sphere,
    cp_local,
    floor,
    jparams,
    integrator,
    dt,
    n_sub,
    max_speed,
    states,
    tau_seq,
    target_seq,
    push,
    push_time,
    sim_time,
    work,
    ab,
    scratch,
    world,
    fext,
    tau,
    armature,
    applied,
    cforce,
    kbuf,
    qbuf,
    status,
    cp_foot,
    foot_frames,
    meas,
):
    for r in prange(states.shape[0]):
        simulate_robot(
            np.int64(r),  # as in report_all: one compiled signature of simulate_robot with simulate_serial's
            topology,
            body_kin,
            gravity,
            groups,
            group_sphere,
            cp_local,
            floor,
            jparams,
            integrator,
            dt,
            n_sub,
            max_speed,
            states,
            tau_seq,
            target_seq,
            push,
            push_time,
            sim_time,
            work,
            ab,
            scratch,
            world,
            fext,
            tau,
            armature,
            applied,
            cforce,
            kbuf,
            qbuf,
            status,
            cp_foot,
            foot_frames,
            meas,
        )
