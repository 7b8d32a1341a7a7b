"""Compiled observation and reward of Rh1Walk-v1, for all robots in one call.

Reads the simulator's flat states and measurements (``dynamics.simulator.MEAS_*``) and the online
reference rings of :class:`rh1_env.gait.online.OnlineGait` at each robot's sample; writes the
observation rows (``rh1_env.command_core.OBS_LAYOUT_V1``), the weighted reward terms
(``REWARD_TERMS_V1`` order) and the measured velocity (heading frame).
"""

from __future__ import annotations

import math

from numba import njit

from ._kernels import _rel, body_observation, pelvis_and_stance, tracking_terms, unit_quaternion


@njit(cache=True)
def observe_reward_v1_kernel(
    states,
    meas,
    nq,
    nfeet,
    slot,
    prev_slot,
    r_q,
    r_com,
    r_comvel,
    r_zmp,
    r_ahead,
    r_feet,
    r_stance,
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
        r20, r21, r22, ox, oy, yaw, c, s = pelvis_and_stance(st, m, soles, r_stance[i, ki])
        o = obs[i]
        contact = body_observation(st, m, o, nq, nj, feet, floor_h, mg, r20, r21, r22, ox, oy, c, s)
        for j in range(nj):
            o[84 + j] = r_q[i, ki, 7 + j]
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
        x, y, z, w = unit_quaternion(st)
        r02 = 2.0 * (x * z + y * w)
        r12 = 2.0 * (y * z - x * w)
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
        # reward terms: v0's eight, then velocity and yaw rate
        t = terms[i]
        acc, done, fl, ti = tracking_terms(
            st,
            m,
            nq,
            nj,
            soles,
            contact,
            r_q[i, ki, 7:],
            r_com[i, ki],
            r_com[i, kp],
            r_zmp[i, ki],
            r_feet[i, ki],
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
            t,
        )
        ev = (mvx - cmd[i, 0]) ** 2 + (mvy - cmd[i, 1]) ** 2
        ew = (wz - cmd[i, 2]) ** 2
        t[8] = weights[8] * math.exp(-ev / scales[4] ** 2)
        t[9] = weights[9] * math.exp(-ew / scales[5] ** 2)
        reward[i] = acc + t[8] + t[9]
        terminated[i] = done
        fallen[i] = fl
        tilt[i] = ti
        for a in range(3):
            prev_com[i, a] = m[a]
