"""Compiled observation and reward of Rh1Walk-v1, for all robots in one call.

Reads the simulator's flat states and measurements (``dynamics.simulator.MEAS_*``) and the online
reference rings of :class:`rh1_env.gait.online.OnlineGait` at each robot's sample; writes the
observation rows (``rh1_env.command_core.OBS_LAYOUT_V1``), the weighted reward terms
(``REWARD_TERMS_V1`` order) and the measured velocity (heading frame).
"""

from __future__ import annotations

import math

from numba import njit

from ._kernels import _rel

NT = 10  # reward terms: zmp, com, joints, feet, progress, alive, torque, energy, velocity, yaw_rate


@njit(cache=True)
def observe_reward_v1_kernel(
    states,
    meas,
    nq,
    nfeet,
    ring,
    slot,
    prev_slot,
    r_q,
    r_com,
    r_comvel,
    r_zmp,
    r_ahead,
    r_feet,
    r_stance,
    r_phase,
    r_steps,
    stride_phase,
    r_mbz,
    cmd,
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
    velocity,
):
    """One row of obs, terms and measured (vx, vy, ωz) per robot (module doc); updates prev_com."""
    N = states.shape[0]
    nj = nq - 7
    feet = 7
    soles = 7 + 3 * nfeet
    na = r_ahead.shape[2]
    for i in range(N):
        st = states[i]
        m = meas[i]
        ki = slot[i]
        kp = prev_slot[i]
        x, y, z, w = st[3], st[4], st[5], st[6]
        n = math.sqrt(x * x + y * y + z * z + w * w)
        x /= n
        y /= n
        z /= n
        w /= n
        r20 = 2.0 * (x * z - y * w)
        r21 = 2.0 * (y * z + x * w)
        r22 = 1.0 - 2.0 * (x * x + y * y)
        r02 = 2.0 * (x * z + y * w)
        r12 = 2.0 * (y * z - x * w)
        # stance sole frame (the reference's support foot; the measured sole pose)
        sf = r_stance[i, ki]
        ox, oy = m[soles + 4 * sf], m[soles + 4 * sf + 1]
        yaw = m[soles + 4 * sf + 3]
        c, s = math.cos(yaw), math.sin(yaw)
        o = obs[i]
        for j in range(nj):
            o[j] = st[7 + j]
            o[21 + j] = st[nq + 6 + j]
            o[84 + j] = r_q[i, ki, 7 + j]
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
        ph = stride_phase[i]
        o[59] = math.sin(2.0 * math.pi * ph)
        o[60] = math.cos(2.0 * math.pi * ph)
        for a in range(2):
            o[61 + 3 * a], o[62 + 3 * a] = _rel(r_steps[i, ki, a, 0], r_steps[i, ki, a, 1], ox, oy, c, s)
            o[63 + 3 * a] = r_steps[i, ki, a, 2] - yaw
        o[67] = cmd[i, 0]
        o[68] = cmd[i, 1]
        o[69] = cmd[i, 2]
        o[70], o[71] = _rel(r_com[i, ki, 0], r_com[i, ki, 1], ox, oy, c, s)
        vx, vy = r_comvel[i, ki, 0], r_comvel[i, ki, 1]
        o[72] = c * vx + s * vy
        o[73] = -s * vx + c * vy
        o[74], o[75] = _rel(r_zmp[i, ki, 0], r_zmp[i, ki, 1], ox, oy, c, s)
        for a in range(na):
            o[76 + 2 * a], o[77 + 2 * a] = _rel(r_ahead[i, ki, a, 0], r_ahead[i, ki, a, 1], ox, oy, c, s)
        o[82], o[83] = _rel(r_mbz[i, ki, 0], r_mbz[i, ki, 1], ox, oy, c, s)
        # measured velocity: COG over the control period, in the pelvis heading frame; yaw rate (world z)
        hy = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
        ch, sh = math.cos(hy), math.sin(hy)
        dvx = (m[0] - prev_com[i, 0]) / control_dt
        dvy = (m[1] - prev_com[i, 1]) / control_dt
        mvx = ch * dvx + sh * dvy
        mvy = -sh * dvx + ch * dvy
        wz = r02 * st[nq + 3] + r12 * st[nq + 4] + r22 * st[nq + 5]
        velocity[i, 0] = mvx
        velocity[i, 1] = mvy
        velocity[i, 2] = wz
        # reward terms
        if contact:
            ez = (m[3] - r_zmp[i, ki, 0]) ** 2 + (m[4] - r_zmp[i, ki, 1]) ** 2
        else:
            ez = 4.0 * scales[0] ** 2
        ec = 0.0
        for a in range(3):
            ec += (m[a] - r_com[i, ki, a]) ** 2
        ej = 0.0
        for j in range(nj):
            ej += (st[7 + j] - r_q[i, ki, 7 + j]) ** 2
        ef = 0.0
        for f in range(2):
            for a in range(2):
                ef += (m[soles + 4 * f + a] - r_feet[i, ki, f, a]) ** 2
        drx = r_com[i, ki, 0] - r_com[i, kp, 0]
        dry = r_com[i, ki, 1] - r_com[i, kp, 1]
        nref = drx * drx + dry * dry
        prog = 0.0
        if nref > 1e-10:
            prog = ((m[0] - prev_com[i, 0]) * drx + (m[1] - prev_com[i, 1]) * dry) / nref
            prog = min(1.5, max(-1.0, prog))
        tq = 0.0
        en = 0.0
        for j in range(nj):
            tq += (applied[i, j] / effort[j]) ** 2
            en += abs(applied[i, j] * st[nq + 6 + j])
        ti = math.acos(min(1.0, max(-1.0, r22)))
        fl = (st[2] - floor_h < min_height) or (ti > max_tilt) or (use_non_foot and non_foot[i])
        done = fl or diverged[i]
        ev = (mvx - cmd[i, 0]) ** 2 + (mvy - cmd[i, 1]) ** 2
        ew = (wz - cmd[i, 2]) ** 2
        t = terms[i]
        t[0] = weights[0] * math.exp(-ez / scales[0] ** 2)
        t[1] = weights[1] * math.exp(-ec / scales[1] ** 2)
        t[2] = weights[2] * math.exp(-ej / scales[2] ** 2)
        t[3] = weights[3] * math.exp(-ef / scales[3] ** 2)
        t[4] = weights[4] * prog
        t[5] = 0.0 if done else weights[5]
        t[6] = -weights[6] * tq / nj
        t[7] = -weights[7] * en * control_dt
        t[8] = weights[8] * math.exp(-ev / scales[4] ** 2)
        t[9] = weights[9] * math.exp(-ew / scales[5] ** 2)
        acc = 0.0
        for a in range(NT):
            acc += t[a]
        reward[i] = acc
        terminated[i] = done
        fallen[i] = fl
        tilt[i] = ti
        for a in range(3):
            prev_com[i, a] = m[a]
    _ = ring
