"""Compiled observation and reward of the walking environment, for all robots in one call.

Reads the simulator's flat states and measurements (``dynamics.simulator.MEAS_*``: COG, ZMP,
foot forces, sole poses — the physics stays in ``dynamics``) and the padded reference arrays of
``rh1_env.core.WalkCore``; writes the observation rows (``rh1_env.core.OBS_LAYOUT``) and the
weighted reward terms (``rh1_env.core.REWARD_TERMS`` order).
"""

from __future__ import annotations

import math

from numba import njit

# Reward-term columns (REWARD_TERMS order).
T_ZMP, T_COM, T_JOINTS, T_FEET, T_PROGRESS, T_ALIVE, T_TORQUE, T_ENERGY = range(8)


@njit(cache=True)
def _rel(px: float, py: float, ox: float, oy: float, c: float, s: float):
    dx, dy = px - ox, py - oy
    return c * dx + s * dy, -s * dx + c * dy


@njit(cache=True)
def _wrap(x: float) -> float:
    """x wrapped to (−π, π]; x itself when it lies within (no rounding). A relative yaw: the footsteps' headings
    are unwrapped, the measured sole's is an atan2."""
    if -math.pi < x <= math.pi:
        return x
    return x - 2.0 * math.pi * math.ceil((x - math.pi) / (2.0 * math.pi))


@njit(cache=True)
def unit_quaternion(st):
    """The pelvis quaternion (x, y, z, w) of a flat state, normalised."""
    x, y, z, w = st[3], st[4], st[5], st[6]
    n = math.sqrt(x * x + y * y + z * z + w * w)
    return x / n, y / n, z / n, w / n


@njit(cache=True)
def pelvis_and_stance(st, m, soles, sf):
    """The third row of the pelvis rotation (from its quaternion, normalised) and the stance sole's
    frame (origin x, y, yaw, cos, sin) from the measured sole poses."""
    x, y, z, w = unit_quaternion(st)
    r20 = 2.0 * (x * z - y * w)
    r21 = 2.0 * (y * z + x * w)
    r22 = 1.0 - 2.0 * (x * x + y * y)
    ox, oy = m[soles + 4 * sf], m[soles + 4 * sf + 1]
    yaw = m[soles + 4 * sf + 3]
    return r20, r21, r22, ox, oy, yaw, math.cos(yaw), math.sin(yaw)


@njit(cache=True)
def body_observation(st, m, o, nq, nj, feet, floor_h, mg, r20, r21, r22, ox, oy, c, s) -> bool:
    """o[0:59]: joints, gravity, base twist, height, COG, ZMP and foot forces (``OBS_LAYOUT`` of v0 and
    v1 alike); returns whether the robot touches the floor."""
    for j in range(nj):
        o[j] = st[7 + j]
        o[21 + j] = st[nq + 6 + j]
    o[42] = -r20
    o[43] = -r21
    o[44] = -r22
    for j in range(6):
        o[45 + j] = st[nq + j]
    o[51] = st[2] - floor_h
    o[52], o[53] = _rel(m[0], m[1], ox, oy, c, s)
    o[54] = m[2] - floor_h
    contact = m[6] > 0.0
    if contact:
        o[55], o[56] = _rel(m[3], m[4], ox, oy, c, s)
    else:
        o[55] = 0.0
        o[56] = 0.0
    o[57] = m[feet + 2] / mg
    o[58] = m[feet + 5] / mg
    return contact


@njit(cache=True)
def tracking_terms(
    st,
    m,
    nq,
    nj,
    soles,
    contact,
    q_ref,
    com_ref,
    com_prev_ref,
    zmp_ref,
    sole_ref,
    prev_com,
    applied,
    effort,
    weights,
    scales,
    control_dt,
    r22,
    floor_h,
    min_height,
    max_tilt,
    non_foot,
    diverged,
    t,
):
    """The eight v0 reward terms into t[0:8] (``REWARD_TERMS`` order; env docstrings) and the termination;
    returns (their sum, done, fallen, tilt)."""
    if contact:
        ez = (m[3] - zmp_ref[0]) ** 2 + (m[4] - zmp_ref[1]) ** 2
    else:
        ez = 4.0 * scales[0] ** 2
    ec = 0.0
    for a in range(3):
        ec += (m[a] - com_ref[a]) ** 2
    ej = 0.0
    for j in range(nj):
        ej += (st[7 + j] - q_ref[j]) ** 2
    ef = 0.0
    for f in range(2):
        for a in range(2):
            ef += (m[soles + 4 * f + a] - sole_ref[f, a]) ** 2
    drx = com_ref[0] - com_prev_ref[0]
    dry = com_ref[1] - com_prev_ref[1]
    nref = drx * drx + dry * dry
    prog = 0.0
    if nref > 1e-10:
        prog = ((m[0] - prev_com[0]) * drx + (m[1] - prev_com[1]) * dry) / nref
        prog = min(1.5, max(-1.0, prog))
    tq = 0.0
    en = 0.0
    for j in range(nj):
        tq += (applied[j] / effort[j]) ** 2
        en += abs(applied[j] * st[nq + 6 + j])
    ti = math.acos(min(1.0, max(-1.0, r22)))
    fl = (st[2] - floor_h < min_height) or (ti > max_tilt) or non_foot
    done = fl or diverged
    t[T_ZMP] = weights[T_ZMP] * math.exp(-ez / scales[0] ** 2)
    t[T_COM] = weights[T_COM] * math.exp(-ec / scales[1] ** 2)
    t[T_JOINTS] = weights[T_JOINTS] * math.exp(-ej / scales[2] ** 2)
    t[T_FEET] = weights[T_FEET] * math.exp(-ef / scales[3] ** 2)
    t[T_PROGRESS] = weights[T_PROGRESS] * prog
    t[T_ALIVE] = 0.0 if done else weights[T_ALIVE]
    t[T_TORQUE] = -weights[T_TORQUE] * tq / nj
    t[T_ENERGY] = -weights[T_ENERGY] * en * control_dt
    acc = 0.0
    for a in range(8):
        acc += t[a]
    return acc, done, fl, ti


@njit(cache=True)
def observe_reward_kernel(
    states,
    meas,
    nq,
    nv,
    nfeet,
    ref_q,
    ref_com,
    ref_zmp,
    ref_stance,
    ref_phase,
    ref_steps,
    ref_sole,
    T,
    k,
    ahead,
    back_k,
    prev_com,
    applied,
    effort,
    mg,
    floor_h,
    control_dt,
    weights,
    scales,
    min_height,
    max_tilt,
    non_foot,
    use_non_foot,
    diverged,
    obs,
    terms,
    reward,
    terminated,
    fallen,
    tilt,
):
    """One row of obs and terms per robot (module doc); updates prev_com."""
    N = states.shape[0]
    nj = nq - 7
    feet = 7
    soles = 7 + 3 * nfeet
    for i in range(N):
        st = states[i]
        m = meas[i]
        ki = k[i]
        r20, r21, r22, ox, oy, yaw, c, s = pelvis_and_stance(st, m, soles, ref_stance[i, ki])
        o = obs[i]
        contact = body_observation(st, m, o, nq, nj, feet, floor_h, mg, r20, r21, r22, ox, oy, c, s)
        for j in range(nj):
            o[67 + 4 * ahead.shape[0] + j] = ref_q[i, ki, j]
        ph = ref_phase[i, ki]
        o[59] = math.sin(2.0 * math.pi * ph)
        o[60] = math.cos(2.0 * math.pi * ph)
        for a in range(2):
            o[61 + 3 * a], o[62 + 3 * a] = _rel(ref_steps[i, ki, a, 0], ref_steps[i, ki, a, 1], ox, oy, c, s)
            o[63 + 3 * a] = _wrap(ref_steps[i, ki, a, 2] - yaw)
        for a in range(ahead.shape[0]):
            ka = min(ki + ahead[a], T[i] - 1)
            o[67 + 2 * a], o[68 + 2 * a] = _rel(ref_com[i, ka, 0], ref_com[i, ka, 1], ox, oy, c, s)
            oz = 67 + 2 * (ahead.shape[0] + a)
            o[oz], o[oz + 1] = _rel(ref_zmp[i, ka, 0], ref_zmp[i, ka, 1], ox, oy, c, s)
        # reward terms
        kp = max(ki - back_k, 0)
        reward[i], done, fl, ti = tracking_terms(
            st,
            m,
            nq,
            nj,
            soles,
            contact,
            ref_q[i, ki],
            ref_com[i, ki],
            ref_com[i, kp],
            ref_zmp[i, ki],
            ref_sole[i, ki],
            prev_com[i],
            applied[i],
            effort,
            weights,
            scales,
            control_dt,
            r22,
            floor_h,
            min_height,
            max_tilt,
            use_non_foot and non_foot[i],
            diverged[i],
            terms[i],
        )
        terminated[i] = done
        fallen[i] = fl
        tilt[i] = ti
        for a in range(3):
            prev_com[i, a] = m[a]
    _ = nv
