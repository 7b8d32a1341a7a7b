"""Compiled observation and reward of Rh1Walk-v1, for all robots in one call.

Reads the simulator's flat states and measurements (``dynamics.simulator.MEAS_*``) and the online
reference rings of :class:`rh1_env.gait.online.OnlineGait` at each robot's sample; writes the
observation rows (``rh1_env.command_core.OBS_LAYOUT_V1``), the weighted reward terms
(``REWARD_TERMS_V1`` order) and the measured velocity (heading frame).

The stride-mean terms compare the means over the last W control steps (``reward_window`` s; by default
one stride, ``agents.eval_v1``'s window: 1.7 s at ``configs/gait.yaml``'s timing) of the measured
(vx, vy, ω_z) and of the command, kept as running sums over a ring of the last W values: they reward
what the evaluation measures, the mean velocity over a stride, not the foot-to-foot sway within it. A
window is updated once per control step (``steps[i]`` advanced), so evaluating again after an autoreset
changes nothing.

The contact-force term penalises each sole's vertical floor force (sampled at the control step) beyond
``CONTACT_FORCE_FREE`` = 1.5 body weights: the scripted walk's soles stay below 1.2 m g (1.17 at most over
16 robots × 10 s; the load moves from foot to foot smoothly), while a quarter of the sole-steps of
``rsl_scratch_smooth.pt``, which stamps, are above 1.5 (up to 3.7).

The heading term compares the pelvis yaw ψ with the reference pelvis's at the same sample. The COG, ZMP and
feet terms hold the robot on the reference's path in the world, while the velocity terms measure in the
robot's own heading frame: a pelvis turned by δ from the reference's walks the commanded velocity along a
direction δ off that path, so the two pull apart by about |v| δ. The 0.5 ms from-scratch policies walk with
their pelvis 0.3–0.5 rad off the reference's (``python -m agents.command_eval --breakdown``; the scripted
controller 0.007 rad), and no other term measures it.
"""

from __future__ import annotations

import math

from numba import njit

from ._kernels import _rel, _wrap, body_observation, pelvis_and_stance, tracking_terms, unit_quaternion

CONTACT_FORCE_FREE = 1.5  # body weights per sole that the contact_force term leaves free (module doc)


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
    actions,
    prev_actions,
    q_lower,
    q_upper,
    steps,
    last_update,
    ring,
    sums,
    prev_sole,
    obs,
    terms,
    reward,
    terminated,
    fallen,
    tilt,
    velocity,
):
    """One row of obs, terms and measured (vx, vy, ωz) per robot (module doc); updates prev_com, the window
    ``ring`` (N, W, 6: measured vx, vy, ω_z, then the command), its running ``sums`` (N, 6) and
    ``prev_sole`` (N, 2, 2)."""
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
            o[63 + 3 * a] = _wrap(r_steps[i, ki, a, 2] - yaw)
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
        hy = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
        ch, sh = math.cos(hy), math.sin(hy)
        dvx = (m[0] - prev_com[i, 0]) / control_dt
        dvy = (m[1] - prev_com[i, 1]) / control_dt
        mvx = ch * dvx + sh * dvy
        mvy = -sh * dvx + ch * dvy
        # ω_z = (R ω)_z = R[2, :] · ω, ω the pelvis angular velocity in the pelvis frame (v's free-flyer layout)
        wz = r20 * st[nq + 3] + r21 * st[nq + 4] + r22 * st[nq + 5]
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
        # stride means (module doc): the last W control steps of the measured velocity and of the command
        W = ring.shape[1]
        sm = sums[i]
        if steps[i] > 0 and steps[i] != last_update[i]:
            slot_w = (steps[i] - 1) % W
            rw = ring[i, slot_w]
            for a in range(6):
                x = (mvx, mvy, wz, cmd[i, 0], cmd[i, 1], cmd[i, 2])[a]
                sm[a] += x - rw[a]
                rw[a] = x
            last_update[i] = steps[i]
        nw = min(steps[i], W)
        if nw > 0:
            evm = ((sm[0] - sm[3]) ** 2 + (sm[1] - sm[4]) ** 2) / (nw * nw)
            ewm = (sm[2] - sm[5]) ** 2 / (nw * nw)
            t[10] = weights[10] * math.exp(-evm / scales[6] ** 2)
            t[11] = weights[11] * math.exp(-ewm / scales[7] ** 2)
        else:
            t[10] = 0.0
            t[11] = 0.0
        # action rate: mean over the joints of (a_t − a_{t−1})² (legged_gym's action_rate)
        da = 0.0
        for j in range(nj):
            da += (actions[i, j] - prev_actions[i, j]) ** 2
        t[12] = -weights[12] * da / nj
        # joint angles beyond the URDF limits, summed (rad): the stops are a spring, not a hard wall
        ex = 0.0
        for j in range(nj):
            qj = st[7 + j]
            if qj > q_upper[j]:
                ex += qj - q_upper[j]
            elif qj < q_lower[j]:
                ex += q_lower[j] - qj
        t[13] = -weights[13] * ex
        # foot slip: horizontal speed (m/s) of each sole over the control period while it carries > 10 % m g
        sl = 0.0
        for f in range(2):
            sx = m[soles + 4 * f]
            sy = m[soles + 4 * f + 1]
            if m[feet + 3 * f + 2] > 0.1 * mg:
                sl += math.sqrt((sx - prev_sole[i, f, 0]) ** 2 + (sy - prev_sole[i, f, 1]) ** 2) / control_dt
            prev_sole[i, f, 0] = sx
            prev_sole[i, f, 1] = sy
        t[14] = -weights[14] * sl
        # contact force: each sole's vertical floor force beyond CONTACT_FORCE_FREE × m g (legged_gym's
        # feet_contact_forces, in body weights): stamping impacts, not the load of a walk
        cf = 0.0
        for f in range(2):
            cf += max(m[feet + 3 * f + 2] / mg - CONTACT_FORCE_FREE, 0.0)
        t[15] = -weights[15] * cf
        # heading: the pelvis yaw against the reference pelvis's (its base quaternion at the same sample),
        # exp(−wrap(ψ − ψ_ref)² / σ²): the world-frame tracking terms follow the reference's path while the
        # velocity terms are taken in the robot's own heading frame, so a turned pelvis pulls them apart (module doc)
        qx, qy, qz, qw = r_q[i, ki, 3], r_q[i, ki, 4], r_q[i, ki, 5], r_q[i, ki, 6]
        hr = math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
        dh = (hy - hr + math.pi) % (2.0 * math.pi) - math.pi
        t[16] = weights[16] * math.exp(-dh * dh / scales[8] ** 2)
        reward[i] = acc + t[8] + t[9] + t[10] + t[11] + t[12] + t[13] + t[14] + t[15] + t[16]
        terminated[i] = done
        fallen[i] = fl
        tilt[i] = ti
        for a in range(3):
            prev_com[i, a] = m[a]
