"""Online, command-following ZMP walking references for N robots (one compiled call per advance).

The batch pipeline (``rh1_env.gait.reference``) plans a whole walk before it starts. This module
makes the same pattern causally, one 5 ms sample at a time, from a velocity command
(vx, vy, ωz) per robot in its heading frame that may change at any sample:

1. **Footsteps, planned online.** A step lasts ``t_single`` (single support) + ``t_double``
   (double support). A step's target is committed from the command in force when the foot
   before it lands, a double support ahead of its own lift-off (it never moves after that);
   every later footstep is re-planned from the current command at every sample. Committing at
   lift-off instead let a command that came late in a double support re-plan the step about to
   swing, and the preview jerked the cart-table ZMP up to 5 cm out of the support polygon.
   The rule is the batch planner's mid-path (``footsteps.py``): from the stance foot's mid-path
   point P and heading θ, P' = P + L (cos(θ + δ/2), sin(θ + δ/2)) + λ (−sin(θ + δ/2), cos(θ + δ/2)),
   θ' = θ + δ, the sole at P' ± (w/2)(−sin θ', cos θ'), with
   L = vx T, δ = ωz T and, for side steps, λ = 2 vy T on the leading foot's steps and 0 on the
   trailing foot's (so the feet never come closer than ``step_width``), T the step period. When
   a step would exceed ``max_step_length``, ``max_side_step`` or ``max_turn_per_step`` at the
   configured period, the period is shortened (single support down to ``min_t_single``).
   The planner follows the command through a rate limit (``command_rate``: 1 m/s², 1 m/s²,
   2 rad/s²), so that a sudden change of the plan does not make the preview controller jerk the
   COG (a stop from 0.19 m/s otherwise threw the cart-table ZMP out of the stance foot for 25 ms).
   A zero command makes the next step a closing step (after a step faster than ``CLOSE_FROM``,
   first a half step: stopping from fast side-stepping in one step threw the cart-table ZMP out of
   the foot) (the swing foot lands beside the stance
   foot, as the batch planner's last step) and the ZMP then returns to mid-feet: the robot
   stands. A command from standing starts a walk ``start_delay`` later (the preview needs to
   see the first weight shift coming), first swinging the foot on the side of the motion.
   **Capture-point stepping** (``set_step_offset``; the environment's ``capture_point``
   section): the next step committed moves its mid-path point by a world-frame offset, within the
   step limits (advance ±``max_step_length``, side step within [0, ``max_side_step``] toward the
   swing side), and the commit uses the offset up; every later footstep follows from it. Closing
   steps take none. The environment sets it from the capture-point error after a push.
2. **ZMP reference** (Kajita 2003): at mid-feet while standing, at the stance sole during single
   support, linear between soles during double support. Piecewise linear in time, so the preview
   sum Σ_{j=1}^{N} Gp(j) p_ref(k + j) over the planned segments is exact in closed form with the
   prefix sums Σ Gp(j) and Σ j Gp(j): a handful of operations per segment instead of N.
3. **Preview control** (Katayama 1985, Kajita 2003; ``preview.py``): the same gains and the same
   loop x_{k+1} = A x_k + B u_k, u_k = −Gi Σe − Gx x_k − Σ Gp(j) p_ref(k + j), in coordinates
   relative to the first mid-feet point, so a constant command reproduces ``generate_reference``
   (``multibody_passes=0``) for the same footsteps.
4. **Swing feet**: the batch planner's profiles (cycloid or quintic), lift pose to target.
5. **Joint references**: Kajita's closed-form leg IK (``legik.py``) under a level pelvis facing
   the feet's mean heading, arms and waist at their nominal pose, and the pelvis position moved
   until the whole-body COG is the reference COG (Newton steps with the COG's constant
   pelvis-translation Jacobian, warm-started from the previous sample): exact to ~1e-9 m, a few
   microseconds per sample, where the batch pipeline's damped least squares needs a whole-body
   Jacobian per iteration. Closed form was chosen over warm-started whole-body iterations
   because it costs a fixed, small amount per sample, has no convergence to watch, and the
   Rh-1's legs have exactly Kajita's structure (checked when the model is read).
6. **Feed-forward**: the contact-consistent inverse dynamics of ``feedforward.py`` (RNEA for
   M a + h, base rows solved for the contact wrench, split in double support by the ZMP
   reference), with v and a by central differences of the reference samples (as
   ``configuration_rates``), every ``ff_stride`` samples and linearly interpolated between.

The generator runs ``lead`` samples ahead of the consumer: samples up to frontier − 1 exist,
torques up to frontier − 3. A command set now acts from the frontier on, which is
``lead`` × 5 ms after the consumer's present (the environment uses 8: 40 ms).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

import dynamics as dyn
from dynamics.kinematics import frame_jacobian_world_aligned, poe_kernel
from dynamics.rnea import rnea_kernel

from .ik import crouched_configuration
from .legik import LegGeometry, leg_ik, legs_com
from .params import GaitConfigError, GaitParams
from .preview import PreviewController

Array = NDArray[np.float64]

# modes
STAND, PENDING, DOUBLE, SINGLE = 0, 1, 2, 3
INF = 1e15

# phase state layout (float64 per robot)
P_MODE, P_K0, P_K1, P_SIDE, P_CLOSE, P_NS = 0, 1, 2, 3, 4, 5
P_FEET = 6  # left (x, y, yaw) 6:9, right 9:12
P_TGT = 12  # swing target (x, y, yaw)
P_A, P_B = 15, 17  # double-support ZMP from A to B
P_PREV = 19  # the command the last committed step was made with (3)
P_NTGT, P_NCLOSE, P_NNS = 22, 25, 26  # the next step, committed at the landing before its lift-off
P_OFF = 27  # step offset (x, y) for the next step committed (capture-point stepping), used up by that commit
P_SIZE = 29

# other per-robot state
S_X = 0  # cart state (3 rows c, ċ, c̈) × (x, y): 0:6, row-major
S_E = 6  # Σe (2)
S_ORIG = 8  # origin (2)
S_OFF = 10  # pelvis − COG offset (3), the IK's warm start
S_K = 13  # frontier: next sample to make
S_RES = 14  # the last COG residual of the IK (m)
S_BAD = 15  # samples whose sole was out of reach
S_FFK = 16  # last sample with a computed feed-forward (−1: none)
S_STEPS = 17  # footsteps placed so far
S_PLAN_END = 18  # the cached plan covers samples before this one (−1: remake it)
S_NSEG = 19  # its segment count
S_CMD = 20  # the command it was made with (3)
S_ECMD = 23  # the command the planner follows (3), slewed toward the command given
S_POFF = 26  # the step offset the cached plan was made with (2)
S_SIZE = 28
PLAN_MARGIN = 160  # samples planned beyond the horizon, so the plan is remade about every 0.8 s at most

# parameters (float64)
(
    PR_DT,
    PR_W,
    PR_H,
    PR_NS,
    PR_ND,
    PR_NSMIN,
    PR_MAXL,
    PR_MAXS,
    PR_MAXT,
    PR_DELAY,
    PR_PROFILE,
    PR_ZC,
    PR_GI,
    PR_GX,
    PR_N,
    PR_STRIDE,
    PR_NITER,
    PR_CMD_EPS,
) = (0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17, 18, 19)
PR_JINV = 20  # 3 × 3 inverse of the COG's pelvis-translation Jacobian
PR_RATE = 29  # slew rates of (vx, vy, ωz) (m/s², m/s², rad/s²)
PR_CZ = 32  # C[2] = −z_c/g of the cart-table output p = C x (``PreviewController.C``)
PR_SIZE = 33

RING = 64  # samples kept per robot (a power of two)
CLOSE_FROM = (0.08, 0.04, 0.15)  # a closing step may follow a step made at up to (vx, vy, ωz) = this
N_SEG = 24  # ZMP segments per horizon at most
AHEAD = (20, 40, 80)  # samples: ZMP reference ahead in the ring (0.1, 0.2, 0.4 s)
HIST = 16  # placed footsteps kept per robot
FULL_TAIL = 48  # fast_forward: samples at its end made with joints and torques (the IK re-converges in ~3)


# ---------------------------------------------------------------------------------------------------------------
# footstep planning


@njit(cache=True)
def _is_zero(cmd: np.ndarray, eps: float) -> bool:
    return abs(cmd[0]) <= eps and abs(cmd[1]) <= eps and abs(cmd[2]) <= eps


@njit(cache=True)
def _single_samples(cmd: np.ndarray, par: np.ndarray) -> float:
    """Single-support samples of a step under ``cmd``: the configured ones, shortened (down to the
    minimum) when the step would exceed a limit at the configured period (module doc)."""
    dt = par[PR_DT]
    T = (par[PR_NS] + par[PR_ND]) * dt
    need = T
    reach = abs(cmd[0]) + 0.5 * par[PR_W] * abs(cmd[2])  # the outer foot's advance per second in a turn
    if reach * T > par[PR_MAXL]:
        need = min(need, par[PR_MAXL] / reach)
    if 2.0 * abs(cmd[1]) * T > par[PR_MAXS]:
        need = min(need, par[PR_MAXS] / (2.0 * abs(cmd[1])))
    if abs(cmd[2]) * T > par[PR_MAXT]:
        need = min(need, par[PR_MAXT] / abs(cmd[2]))
    ns = par[PR_NS]
    if need < T:
        ns = max(par[PR_NSMIN], math.floor(need / dt + 1e-9) - par[PR_ND])
    return ns


@njit(cache=True)
def _plan_step(
    ph: np.ndarray,
    swing: int,
    cmd: np.ndarray,
    par: np.ndarray,
    ns: float,
    out: np.ndarray,
    ox: float = 0.0,
    oy: float = 0.0,
) -> None:
    """out = (x, y, yaw) of the swing foot's target from the stance foot and the command (module doc), its
    mid-path point moved by the world-frame offset (ox, oy) (capture-point stepping, module doc item 1) as far
    as the step limits allow: the advance within ±``max_step_length`` (less a turn's outer-foot share), the
    side step within [0, ``max_side_step``] toward the swing foot's side (the feet never closer than
    ``step_width``)."""
    stance = 1 - swing
    sx, sy, th = ph[P_FEET + 3 * stance], ph[P_FEET + 3 * stance + 1], ph[P_FEET + 3 * stance + 2]
    w = par[PR_W]
    sig_st = 1.0 if stance == 0 else -1.0
    px = sx + sig_st * 0.5 * w * math.sin(th)
    py = sy - sig_st * 0.5 * w * math.cos(th)
    T = (ns + par[PR_ND]) * par[PR_DT]
    d = min(max(cmd[2] * T, -par[PR_MAXT]), par[PR_MAXT])
    lmax = max(par[PR_MAXL] - 0.5 * par[PR_W] * abs(d), 0.0)  # the outer foot of a turn moves this much more
    L = min(max(cmd[0] * T, -lmax), lmax)
    lat = 0.0
    if (cmd[1] > 0.0 and swing == 0) or (cmd[1] < 0.0 and swing == 1):
        lat = min(max(2.0 * cmd[1] * T, -par[PR_MAXS]), par[PR_MAXS])
    chord = th + 0.5 * d
    cc, sc = math.cos(chord), math.sin(chord)
    if ox != 0.0 or oy != 0.0:
        # the offset in the chord frame, shrunk until the step is within the limits' ellipse
        # (L/lmax)² + (λ/max_side_step)² ≤ max(1, the planned step's): the legs reach the corners of the box
        # only one axis at a time
        fo, lo = cc * ox + sc * oy, -sc * ox + cc * oy
        ms = par[PR_MAXS]
        r0 = max(1.0, (L / max(lmax, 1e-9)) ** 2 + (lat / ms) ** 2)
        f = 1.0
        for _ in range(30):
            L1 = min(max(L + f * fo, -lmax), lmax)
            lat1 = lat + f * lo
            lat1 = min(max(lat1, 0.0), ms) if swing == 0 else min(max(lat1, -ms), 0.0)
            if (L1 / max(lmax, 1e-9)) ** 2 + (lat1 / ms) ** 2 <= r0 + 1e-12:
                break
            f *= 0.8
        else:
            L1, lat1 = L, lat
        L, lat = L1, lat1
    px += L * cc - lat * sc
    py += L * sc + lat * cc
    th2 = th + d
    sig = 1.0 if swing == 0 else -1.0
    out[0] = px - sig * 0.5 * w * math.sin(th2)
    out[1] = py + sig * 0.5 * w * math.cos(th2)
    out[2] = th2


@njit(cache=True)
def _first_swing(cmd: np.ndarray, eps: float) -> int:
    """The foot that leads a walk from standing: the one on the side of the motion (right when straight)."""
    if cmd[1] > eps or (abs(cmd[1]) <= eps and cmd[2] > eps):
        return 0
    return 1


@njit(cache=True)
def _take_offset(ph: np.ndarray) -> tuple:
    """The pending step offset (x, y), used up (capture-point stepping, module doc item 1)."""
    ox, oy = ph[P_OFF], ph[P_OFF + 1]
    ph[P_OFF] = 0.0
    ph[P_OFF + 1] = 0.0
    return ox, oy


@njit(cache=True)
def _commit_step(ph: np.ndarray, side: int, cmd: np.ndarray, par: np.ndarray, tgt: np.ndarray) -> None:
    """Commit the next step of foot ``side`` from the command (module doc, item 1): its target, period and
    whether it closes the walk, into P_NTGT, P_NNS, P_NCLOSE."""
    eps = par[PR_CMD_EPS]
    # a step closes only after a slow one; from a faster step a zero command takes a half step first
    step = ph[P_PREV : P_PREV + 3]
    slow = abs(step[0]) <= CLOSE_FROM[0] and abs(step[1]) <= CLOSE_FROM[1] and abs(step[2]) <= CLOSE_FROM[2]
    if _is_zero(cmd, eps) and not slow:
        for a in range(3):
            step[a] *= 0.5
    else:
        for a in range(3):
            step[a] = cmd[a]
    ns = _single_samples(step, par)
    close = _is_zero(step, eps)
    if close:  # a closing step lands beside the stance foot: no offset
        _plan_step(ph, side, step, par, ns, tgt)
    else:  # the step offset is used up by this commit
        ox, oy = _take_offset(ph)
        _plan_step(ph, side, step, par, ns, tgt, ox, oy)
    ph[P_NTGT], ph[P_NTGT + 1], ph[P_NTGT + 2] = tgt[0], tgt[1], tgt[2]
    ph[P_NCLOSE] = 1.0 if close else 0.0
    ph[P_NNS] = ns


@njit(cache=True)
def _advance_phase(ph: np.ndarray, cmd: np.ndarray, par: np.ndarray, tgt: np.ndarray) -> None:
    """Leave the current phase at its end sample k1 for the next one (module doc). STAND never ends here."""
    mode = int(ph[P_MODE])
    k1 = ph[P_K1]
    if mode == PENDING:
        side = int(ph[P_SIDE])
        st = 1 - side
        ph[P_A] = 0.5 * (ph[P_FEET] + ph[P_FEET + 3])
        ph[P_A + 1] = 0.5 * (ph[P_FEET + 1] + ph[P_FEET + 4])
        ph[P_B] = ph[P_FEET + 3 * st]
        ph[P_B + 1] = ph[P_FEET + 3 * st + 1]
        ph[P_MODE] = DOUBLE
        ph[P_K0] = k1
        ph[P_K1] = k1 + par[PR_ND]
        _commit_step(ph, side, cmd, par, tgt)
    elif mode == DOUBLE:
        side = int(ph[P_SIDE])
        if side < 0:
            ph[P_MODE] = STAND
            ph[P_K0] = k1
            ph[P_K1] = INF
            return
        if ph[P_NCLOSE] < 0.5 and (ph[P_OFF] != 0.0 or ph[P_OFF + 1] != 0.0):
            # capture-point stepping: the step about to swing is re-planned with the latest offset
            ox, oy = _take_offset(ph)
            _plan_step(ph, side, ph[P_PREV : P_PREV + 3], par, ph[P_NNS], tgt, ox, oy)
            ph[P_NTGT], ph[P_NTGT + 1], ph[P_NTGT + 2] = tgt[0], tgt[1], tgt[2]
        for c in range(3):
            ph[P_TGT + c] = ph[P_NTGT + c]
        ph[P_CLOSE] = ph[P_NCLOSE]
        ph[P_NS] = ph[P_NNS]
        ph[P_MODE] = SINGLE
        ph[P_K0] = k1
        ph[P_K1] = k1 + ph[P_NS]
    elif mode == SINGLE:
        side = int(ph[P_SIDE])
        st = 1 - side
        for c in range(3):
            ph[P_FEET + 3 * side + c] = ph[P_TGT + c]
        ph[P_A] = ph[P_FEET + 3 * st]
        ph[P_A + 1] = ph[P_FEET + 3 * st + 1]
        if ph[P_CLOSE] > 0.5:  # committed before its lift-off: a closing step ends in standing
            ph[P_B] = 0.5 * (ph[P_FEET] + ph[P_FEET + 3])
            ph[P_B + 1] = 0.5 * (ph[P_FEET + 1] + ph[P_FEET + 4])
            ph[P_SIDE] = -1.0
        else:
            ph[P_B] = ph[P_TGT]
            ph[P_B + 1] = ph[P_TGT + 1]
            ph[P_SIDE] = float(st)
            _commit_step(ph, st, cmd, par, tgt)
        ph[P_MODE] = DOUBLE
        ph[P_K0] = k1
        ph[P_K1] = k1 + par[PR_ND]


@njit(cache=True)
def _segment(ph: np.ndarray, seg: np.ndarray, n: int) -> None:
    """seg[n] = (k0, k1, ax, ay, bx, by): the ZMP reference of the current phase (linear a → b)."""
    mode = int(ph[P_MODE])
    seg[n, 0] = ph[P_K0]
    seg[n, 1] = ph[P_K1]
    if mode == STAND or mode == PENDING:
        mx = 0.5 * (ph[P_FEET] + ph[P_FEET + 3])
        my = 0.5 * (ph[P_FEET + 1] + ph[P_FEET + 4])
        seg[n, 2], seg[n, 3], seg[n, 4], seg[n, 5] = mx, my, mx, my
    elif mode == DOUBLE:
        seg[n, 2], seg[n, 3], seg[n, 4], seg[n, 5] = ph[P_A], ph[P_A + 1], ph[P_B], ph[P_B + 1]
    else:
        st = 1 - int(ph[P_SIDE])
        x, y = ph[P_FEET + 3 * st], ph[P_FEET + 3 * st + 1]
        seg[n, 2], seg[n, 3], seg[n, 4], seg[n, 5] = x, y, x, y


@njit(cache=True)
def _plan_horizon(
    ph: np.ndarray,
    cmd: np.ndarray,
    par: np.ndarray,
    k_end: float,
    seg: np.ndarray,
    steps: np.ndarray,
    vph: np.ndarray,
    tgt: np.ndarray,
) -> int:
    """The ZMP segments from the current phase until ``k_end`` under the current command (the future
    footsteps planned, not committed), and the next two footsteps to be placed (``steps`` (2, 3));
    returns the number of segments. ``vph``: scratch phase state."""
    for c in range(P_SIZE):
        vph[c] = ph[c]
    n = 0
    nsteps = 0
    while True:
        _segment(vph, seg, n)
        n += 1
        mode = int(vph[P_MODE])
        if mode == SINGLE and nsteps < 2:
            for c in range(3):
                steps[nsteps, c] = vph[P_TGT + c]
            nsteps += 1
        if mode == STAND or vph[P_K1] >= k_end or n == seg.shape[0]:
            break
        if mode == DOUBLE and int(vph[P_SIDE]) < 0:
            # the walk ends: the last segment holds mid-feet
            _advance_phase(vph, cmd, par, tgt)
            continue
        _advance_phase(vph, cmd, par, tgt)
    # no more steps within the horizon: the feet stay where they are (left, then right)
    while nsteps < 2:
        f = nsteps
        for c in range(3):
            steps[nsteps, c] = vph[P_FEET + 3 * f + c]
        nsteps += 1
    return n


@njit(cache=True)
def _zmp_at(seg: np.ndarray, n: int, k: float, out: np.ndarray) -> None:
    for s in range(n):
        if k < seg[s, 1] or s == n - 1:
            lam = 0.0
            if seg[s, 1] < INF and seg[s, 1] > seg[s, 0]:
                lam = min(max((k - seg[s, 0]) / (seg[s, 1] - seg[s, 0]), 0.0), 1.0)
            out[0] = seg[s, 2] + lam * (seg[s, 4] - seg[s, 2])
            out[1] = seg[s, 3] + lam * (seg[s, 5] - seg[s, 3])
            return


@njit(cache=True)
def _preview_sum(
    seg: np.ndarray, n: int, K: float, Nh: int, S0: np.ndarray, S1: np.ndarray, ox: float, oy: float, out: np.ndarray
) -> None:
    """out = Σ_{j=1}^{Nh} Gp(j) (p_ref(K + j) − origin) over the linear segments, with the prefix sums
    S0[m] = Σ_{j≤m} Gp(j) and S1[m] = Σ_{j≤m} j Gp(j) (module doc, item 2)."""
    sx = 0.0
    sy = 0.0
    for s in range(n):
        ka, kb = seg[s, 0], seg[s, 1]
        ja = max(1, int(ka - K))
        jb = Nh if (s == n - 1 or kb >= INF) else min(Nh, int(kb - K) - 1)  # inclusive
        if jb < ja:
            continue
        g0 = S0[jb] - S0[ja - 1]
        g1 = S1[jb] - S1[ja - 1]
        ax, ay = seg[s, 2] - ox, seg[s, 3] - oy
        if kb < INF and kb > ka:
            rx = (seg[s, 4] - seg[s, 2]) / (kb - ka)
            ry = (seg[s, 5] - seg[s, 3]) / (kb - ka)
        else:
            rx = 0.0
            ry = 0.0
        sx += (ax + (K - ka) * rx) * g0 + rx * g1
        sy += (ay + (K - ka) * ry) * g0 + ry * g1
    out[0] = sx
    out[1] = sy


@njit(cache=True)
def _profile(code: int, tau: float) -> tuple:
    """(s, h) of the batch planner's swing profiles (``footsteps._profile``): 0 cycloid, 1 quintic."""
    if code == 0:
        w = 2.0 * math.pi * tau
        return tau - math.sin(w) / (2.0 * math.pi), 0.5 * (1.0 - math.cos(w))
    s = tau**3 * (10.0 + tau * (-15.0 + 6.0 * tau))
    u = 2.0 * tau if tau < 0.5 else 2.0 - 2.0 * tau
    return s, u**3 * (10.0 + u * (-15.0 + 6.0 * u))


# ---------------------------------------------------------------------------------------------------------------
# feed-forward


@njit(cache=True)
def _solve6(A: np.ndarray, b: np.ndarray, x: np.ndarray) -> bool:
    """x = A⁻¹ b for a 6 × 6 A by Gaussian elimination with partial pivoting (A, b overwritten)."""
    n = 6
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(A[r, c]) > abs(A[p, c]):
                p = r
        if abs(A[p, c]) < 1e-14:
            return False
        if p != c:
            for k in range(n):
                A[c, k], A[p, k] = A[p, k], A[c, k]
            b[c], b[p] = b[p], b[c]
        for r in range(c + 1, n):
            f = A[r, c] / A[c, c]
            for k in range(c, n):
                A[r, k] -= f * A[c, k]
            b[r] -= f * b[c]
    for r in range(n - 1, -1, -1):
        acc = b[r]
        for k in range(r + 1, n):
            acc -= A[r, k] * x[k]
        x[r] = acc / A[r, r]
    return True


@njit(cache=True)
def _feedforward(
    topology,
    body_kin,
    gravity,
    twist_home,
    home_pose,
    frame_parent,
    frame_placement,
    fid_l,
    fid_r,
    q,
    v,
    a,
    cl,
    cr,
    zx,
    zy,
    work,
    poe,
    oMi,
    joint_twists,
    oMf,
    exp_work,
    Jl,
    Jr,
    M6,
    w6,
    W,
    b,
    out,
):
    """Contact-consistent inverse dynamics of one reference sample (``feedforward.py``'s equations)."""
    rnea_kernel(topology, body_kin, gravity, q, v, a, work, b)
    poe_kernel(topology, twist_home, home_pose, frame_parent, frame_placement, q, poe, oMi, joint_twists, oMf, exp_work)
    frame_jacobian_world_aligned(topology, frame_parent, oMf, oMi, joint_twists, fid_l, Jl)
    frame_jacobian_world_aligned(topology, frame_parent, oMf, oMi, joint_twists, fid_r, Jr)
    nj = out.shape[0]
    if cl and cr:
        plx, ply = oMf[fid_l, 0, 3], oMf[fid_l, 1, 3]
        dx, dy = oMf[fid_r, 0, 3] - plx, oMf[fid_r, 1, 3] - ply
        dd = max(dx * dx + dy * dy, 1e-12)
        al = min(max(((zx - plx) * dx + (zy - ply) * dy) / dd, 0.0), 1.0)
        # X = [[1, 0], [hat(p_l − p_r), 1]]; the right share of W about the left sole moved to the right sole
        ex = oMf[fid_l, 0, 3] - oMf[fid_r, 0, 3]
        ey = oMf[fid_l, 1, 3] - oMf[fid_r, 1, 3]
        ez = oMf[fid_l, 2, 3] - oMf[fid_r, 2, 3]
        # M6 = (1 − α) Jl_baseᵀ + α Jr_baseᵀ X
        for r in range(6):
            for c in range(6):
                acc = (1.0 - al) * Jl[c, r]
                # (Jr_baseᵀ X)[r, c] = Σ_k Jr[k, r] X[k, c]
                if c < 3:
                    # X[k, c] for k < 3: δ; k ≥ 3: hat(e)[k−3, c]
                    xs = Jr[c, r]
                    h0 = 0.0
                    if c == 0:
                        h0 = Jr[4, r] * ez - Jr[5, r] * ey
                    elif c == 1:
                        h0 = -Jr[3, r] * ez + Jr[5, r] * ex
                    else:
                        h0 = Jr[3, r] * ey - Jr[4, r] * ex
                    acc += al * (xs + h0)
                else:
                    acc += al * Jr[c, r]
                M6[r, c] = acc
            w6[r] = b[r]
        _solve6(M6, w6, W)
        # right wrench X W
        wr0, wr1, wr2 = W[0], W[1], W[2]
        wr3 = W[3] + (ey * W[2] - ez * W[1])
        wr4 = W[4] + (ez * W[0] - ex * W[2])
        wr5 = W[5] + (ex * W[1] - ey * W[0])
        for j in range(nj):
            col = 6 + j
            accl = 0.0
            for k in range(6):
                accl += Jl[k, col] * W[k]
            accr = (
                Jr[0, col] * wr0
                + Jr[1, col] * wr1
                + Jr[2, col] * wr2
                + Jr[3, col] * wr3
                + Jr[4, col] * wr4
                + Jr[5, col] * wr5
            )
            out[j] = b[col] - (1.0 - al) * accl - al * accr
    else:
        J = Jl if cl else Jr
        for r in range(6):
            for c in range(6):
                M6[r, c] = J[c, r]
            w6[r] = b[r]
        _solve6(M6, w6, W)
        for j in range(nj):
            col = 6 + j
            acc = 0.0
            for k in range(6):
                acc += J[k, col] * W[k]
            out[j] = b[col] - acc


# ---------------------------------------------------------------------------------------------------------------
# the sample loop


@njit(cache=True)
def _make_sample(
    i,
    ph,
    st,
    cmd,
    par,
    S0,
    S1,
    geo,
    q_nom,
    leg_cols,
    seg,
    steps,
    vph,
    tgt,
    zr,
    pre,
    work,
    pel,
    Rp,
    ptmp,
    qleg,
    com,
    soleT,
    Rf,
    r_com,
    r_comvel,
    r_zmp,
    r_cart,
    r_ahead,
    r_feet,
    r_contact,
    r_phase,
    r_stance,
    r_q,
    r_steps,
    r_stride,
    joints,
):
    """Make sample K = st[S_K] of robot i into the rings (module doc, items 1–5); without ``joints``
    (a fast-forward) the joint reference (item 5) is left out."""
    K = st[S_K]
    eps = par[PR_CMD_EPS]
    # the command the planner follows moves toward the one given at a bounded rate (module doc, item 1)
    target = cmd
    cmd = st[S_ECMD : S_ECMD + 3]
    for a in range(3):
        step = par[PR_RATE + a] * par[PR_DT]
        cmd[a] += min(max(target[a] - cmd[a], -step), step)
    # events: a command from standing (or its withdrawal before the walk starts), then phase ends
    mode = int(ph[P_MODE])
    if mode == STAND and not _is_zero(cmd, eps):
        ph[P_MODE] = PENDING
        ph[P_K0] = K
        ph[P_K1] = K + par[PR_DELAY]
        ph[P_SIDE] = float(_first_swing(cmd, eps))
        st[S_PLAN_END] = -1.0
    while ph[P_K1] <= K:
        was_single = int(ph[P_MODE]) == SINGLE
        _advance_phase(ph, cmd, par, tgt)
        st[S_PLAN_END] = -1.0
        if was_single:
            st[S_STEPS] += 1
    Nh = int(par[PR_N])
    # the plan is remade after an event, a command change, or when the horizon outruns it
    if (
        K + Nh + 1 > st[S_PLAN_END]
        or cmd[0] != st[S_CMD]
        or cmd[1] != st[S_CMD + 1]
        or cmd[2] != st[S_CMD + 2]
        or ph[P_OFF] != st[S_POFF]
        or ph[P_OFF + 1] != st[S_POFF + 1]
    ):
        st[S_NSEG] = _plan_horizon(ph, cmd, par, K + Nh + 1 + PLAN_MARGIN, seg, steps, vph, tgt)
        st[S_PLAN_END] = K + Nh + 1 + PLAN_MARGIN
        st[S_CMD], st[S_CMD + 1], st[S_CMD + 2] = cmd[0], cmd[1], cmd[2]
        st[S_POFF], st[S_POFF + 1] = ph[P_OFF], ph[P_OFF + 1]
    n = int(st[S_NSEG])
    _zmp_at(seg, n, K, zr)
    ox, oy = st[S_ORIG], st[S_ORIG + 1]
    _preview_sum(seg, n, K, Nh, S0, S1, ox, oy, pre)
    slot = int(K) % RING
    zc = par[PR_ZC]
    x = st[S_X : S_X + 6]
    for ax in range(2):
        r_com[i, slot, ax] = x[ax] + (ox if ax == 0 else oy)
        r_comvel[i, slot, ax] = x[2 + ax]
        r_cart[i, slot, ax] = x[ax] + par[PR_CZ] * x[4 + ax] + (ox if ax == 0 else oy)
        r_zmp[i, slot, ax] = zr[ax]
    r_com[i, slot, 2] = zc
    for a in range(3):
        _zmp_at(seg, n, K + AHEAD[a], ptmp)
        r_ahead[i, slot, a, 0] = ptmp[0]
        r_ahead[i, slot, a, 1] = ptmp[1]
    for s in range(2):
        for c in range(3):
            r_steps[i, slot, s, c] = steps[s, c]
    # cart-table update (x and y share the gains)
    gi = par[PR_GI]
    for ax in range(2):
        c0, c1, c2 = x[ax], x[2 + ax], x[4 + ax]
        e = c0 + par[PR_CZ] * c2 - (zr[ax] - (ox if ax == 0 else oy))
        st[S_E + ax] += e
        u = -gi * st[S_E + ax] - (par[PR_GX] * c0 + par[PR_GX + 1] * c1 + par[PR_GX + 2] * c2) - pre[ax]
        dt = par[PR_DT]
        x[ax] = c0 + dt * c1 + 0.5 * dt * dt * c2 + dt**3 / 6.0 * u
        x[2 + ax] = c1 + dt * c2 + 0.5 * dt * dt * u
        x[4 + ax] = c2 + dt * u
    # feet
    mode = int(ph[P_MODE])
    for s in range(2):
        r_feet[i, slot, s, 0] = ph[P_FEET + 3 * s]
        r_feet[i, slot, s, 1] = ph[P_FEET + 3 * s + 1]
        r_feet[i, slot, s, 2] = 0.0
        r_feet[i, slot, s, 3] = ph[P_FEET + 3 * s + 2]
        r_contact[i, slot, s] = 1.0
    if mode == SINGLE:
        side = int(ph[P_SIDE])
        tau = (K - ph[P_K0]) / ph[P_NS]
        sp, hp = _profile(int(par[PR_PROFILE]), tau)
        for c in range(2):
            r_feet[i, slot, side, c] = ph[P_FEET + 3 * side + c] + sp * (ph[P_TGT + c] - ph[P_FEET + 3 * side + c])
        r_feet[i, slot, side, 2] = par[PR_H] * hp
        r_feet[i, slot, side, 3] = ph[P_FEET + 3 * side + 2] + sp * (ph[P_TGT + 2] - ph[P_FEET + 3 * side + 2])
        r_contact[i, slot, side] = 0.0
        r_phase[i, slot] = 1.0 if side == 1 else 2.0
        r_stance[i, slot] = 1 - side
        r_stride[i, slot] = 0.5 * ((st[S_STEPS] % 2.0) + (K - ph[P_K0]) / (ph[P_NS] + par[PR_ND]))
    else:
        r_phase[i, slot] = 0.0
        r_stride[i, slot] = 0.0
        if mode == DOUBLE and st[S_STEPS] >= 1.0:
            r_stride[i, slot] = 0.5 * (
                ((st[S_STEPS] - 1.0) % 2.0) + (ph[P_NS] + K - ph[P_K0]) / (ph[P_NS] + par[PR_ND])
            )
        nxt = int(ph[P_SIDE])
        if mode == DOUBLE and nxt >= 0:
            r_stance[i, slot] = 1 - nxt
        elif mode == PENDING:
            r_stance[i, slot] = 1 - nxt
        else:
            r_stance[i, slot] = 0
    if not joints:
        st[S_K] = K + 1
        return
    # joint reference: level pelvis facing the feet's mean heading, COG on the reference (module doc, item 5)
    yl, yr = r_feet[i, slot, 0, 3], r_feet[i, slot, 1, 3]
    psi = math.atan2(math.sin(yl) + math.sin(yr), math.cos(yl) + math.cos(yr))
    cps, sps = math.cos(psi), math.sin(psi)
    for r in range(3):
        for c in range(3):
            Rp[r, c] = 0.0
    Rp[0, 0], Rp[0, 1], Rp[1, 0], Rp[1, 1], Rp[2, 2] = cps, -sps, sps, cps, 1.0
    for s in range(2):
        yaw = r_feet[i, slot, s, 3]
        cy, sy = math.cos(yaw), math.sin(yaw)
        Rf[s, 0, 0], Rf[s, 0, 1], Rf[s, 0, 2] = cy, -sy, 0.0
        Rf[s, 1, 0], Rf[s, 1, 1], Rf[s, 1, 2] = sy, cy, 0.0
        Rf[s, 2, 0], Rf[s, 2, 1], Rf[s, 2, 2] = 0.0, 0.0, 1.0
        for c in range(3):
            soleT[s, c] = r_feet[i, slot, s, c]
    cref0, cref1, cref2 = r_com[i, slot, 0], r_com[i, slot, 1], r_com[i, slot, 2]
    for c in range(3):
        pel[c] = r_com[i, slot, c] + st[S_OFF + c]
    niter = int(par[PR_NITER])
    bad = False
    res = 0.0
    for it in range(niter + 1):
        ok = leg_ik(geo, 0, pel, Rp, soleT[0], Rf[0], qleg, 0, work)
        ok &= leg_ik(geo, 1, pel, Rp, soleT[1], Rf[1], qleg, 6, work)
        bad = not ok
        if it == niter:
            break
        legs_com(geo, pel, Rp, qleg, com, work)
        e0, e1, e2 = cref0 - com[0], cref1 - com[1], cref2 - com[2]
        res = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
        if res < 1e-10:
            break
        for r in range(3):
            pel[r] += par[PR_JINV + 3 * r] * e0 + par[PR_JINV + 3 * r + 1] * e1 + par[PR_JINV + 3 * r + 2] * e2
    st[S_RES] = res
    if bad:
        st[S_BAD] += 1
    for c in range(3):
        st[S_OFF + c] = pel[c] - r_com[i, slot, c]
    nq = r_q.shape[2]
    for c in range(nq):
        r_q[i, slot, c] = q_nom[c]
    r_q[i, slot, 0], r_q[i, slot, 1], r_q[i, slot, 2] = pel[0], pel[1], pel[2]
    r_q[i, slot, 3], r_q[i, slot, 4] = 0.0, 0.0
    r_q[i, slot, 5], r_q[i, slot, 6] = math.sin(0.5 * psi), math.cos(0.5 * psi)
    for j in range(12):
        r_q[i, slot, 7 + leg_cols[j]] = qleg[j]
    st[S_K] = K + 1


@njit(cache=True)
def _base_rates(q0: np.ndarray, q1: np.ndarray, q2: np.ndarray, h: float, out: np.ndarray) -> None:
    """Central-difference v at sample 1 from samples 0 and 2 (``configuration_rates``): base body
    twist of a level, yawing pelvis (R₁ᵀ Δp / 2h, yaw rate about z), joint rates."""
    psi = 2.0 * math.atan2(q1[5], q1[6])
    c, s = math.cos(psi), math.sin(psi)
    dx, dy, dz = q2[0] - q0[0], q2[1] - q0[1], q2[2] - q0[2]
    out[0] = (c * dx + s * dy) / h
    out[1] = (-s * dx + c * dy) / h
    out[2] = dz / h
    out[3] = 0.0
    out[4] = 0.0
    y0 = 2.0 * math.atan2(q0[5], q0[6])
    y2 = 2.0 * math.atan2(q2[5], q2[6])
    d = y2 - y0
    d = math.atan2(math.sin(d), math.cos(d))
    out[5] = d / h
    for j in range(7, q0.shape[0]):
        out[j - 1] = (q2[j] - q0[j]) / h


@njit(cache=True)
def _advance_robot(
    i,
    n_samples,
    n_full,
    ph_all,
    st_all,
    cmd,
    par,
    S0,
    S1,
    geo,
    q_nom,
    leg_cols,
    topology,
    body_kin,
    gravity,
    twist_home,
    home_pose,
    frame_parent,
    frame_placement,
    fid_l,
    fid_r,
    seg_all,
    steps_all,
    r_com,
    r_comvel,
    r_zmp,
    r_cart,
    r_ahead,
    r_feet,
    r_contact,
    r_phase,
    r_stance,
    r_q,
    r_tau,
    r_steps,
    r_stride,
    r_mbz,
):
    """Make ``n_samples`` more samples of robot i, torques and the reference motion's own (multibody) ZMP
    included. Only the last ``n_full`` get joints and torques (a fast-forward: the others' joint and torque
    ring slots are overwritten before anything reads them; the IK re-converges from its warm start)."""
    nb = topology.shape[0]
    nv = r_q.shape[2] - 1
    nj = r_tau.shape[2]
    stride = int(par[PR_STRIDE])
    dt = par[PR_DT]
    seg = seg_all[i]
    steps = steps_all[i]
    vph = np.empty(P_SIZE)
    tgt = np.empty(3)
    zr = np.empty(2)
    pre = np.empty(2)
    work = np.empty((3, 3, 3))
    pel = np.empty(3)
    Rp = np.empty((3, 3))
    ptmp = np.empty(2)
    qleg = np.empty(12)
    com = np.empty(3)
    soleT = np.empty((2, 3))
    Rf = np.empty((2, 3, 3))
    # feed-forward buffers
    bw = np.empty((nb, 30))
    poe = np.empty((nb, 4, 4))
    oMi = np.empty((nb, 4, 4))
    jt = np.empty((nb, 6))
    oMf = np.empty((frame_parent.shape[0], 4, 4))
    ew = np.empty((4, 4))
    Jl = np.empty((6, nv))
    Jr = np.empty((6, nv))
    M6 = np.empty((6, 6))
    w6 = np.empty(6)
    W = np.empty(6)
    b = np.empty(nv)
    vm = np.empty(nv)
    vp = np.empty(nv)
    vc = np.empty(nv)
    am = np.empty(nv)
    tau = np.empty(nj)
    for _s in range(n_samples):
        full = _s >= n_samples - n_full
        if not full:
            st_all[i, S_FFK] = -1.0  # no torque to interpolate from
        _make_sample(
            i,
            ph_all[i],
            st_all[i],
            cmd[i],
            par,
            S0,
            S1,
            geo,
            q_nom,
            leg_cols,
            seg,
            steps,
            vph,
            tgt,
            zr,
            pre,
            work,
            pel,
            Rp,
            ptmp,
            qleg,
            com,
            soleT,
            Rf,
            r_com,
            r_comvel,
            r_zmp,
            r_cart,
            r_ahead,
            r_feet,
            r_contact,
            r_phase,
            r_stance,
            r_q,
            r_steps,
            r_stride,
            full,
        )
        K = int(st_all[i, S_K]) - 1  # the sample just made
        m = K - 2
        if m < 0 or m % stride != 0:
            continue
        if n_full < n_samples and _s < n_samples - n_full + 4:  # fast-forward: m's neighbours must have joints
            continue
        lo2, lo1, hi1, hi2 = max(m - 2, 0), max(m - 1, 0), m + 1, m + 2
        _base_rates(r_q[i, lo1 % RING], r_q[i, m % RING], r_q[i, hi1 % RING], (hi1 - lo1) * dt, vc)
        _base_rates(r_q[i, lo2 % RING], r_q[i, lo1 % RING], r_q[i, m % RING], max(m - lo2, 1) * dt, vm)
        _base_rates(r_q[i, m % RING], r_q[i, hi1 % RING], r_q[i, hi2 % RING], 2.0 * dt, vp)
        hh = (2.0 if m >= 1 else 1.0) * dt
        for c in range(nv):
            am[c] = (vp[c] - vm[c]) / hh if m >= 1 else (vp[c] - vc[c]) / dt
        ms = m % RING
        _feedforward(
            topology,
            body_kin,
            gravity,
            twist_home,
            home_pose,
            frame_parent,
            frame_placement,
            fid_l,
            fid_r,
            r_q[i, ms],
            vc,
            am,
            r_contact[i, ms, 0] > 0.5,
            r_contact[i, ms, 1] > 0.5,
            r_zmp[i, ms, 0],
            r_zmp[i, ms, 1],
            bw,
            poe,
            oMi,
            jt,
            oMf,
            ew,
            Jl,
            Jr,
            M6,
            w6,
            W,
            b,
            tau,
        )
        # the multibody ZMP of the reference motion: RNEA's base wrench b[:6] (base frame) moved to the
        # world (``reference.multibody_zmp``); the pelvis is level, R = Rz(ψ)
        qm = r_q[i, ms]
        psi = 2.0 * math.atan2(qm[5], qm[6])
        cp, sp = math.cos(psi), math.sin(psi)
        fx, fy, fz = cp * b[0] - sp * b[1], sp * b[0] + cp * b[1], b[2]
        tx = cp * b[3] - sp * b[4] + (qm[1] * fz - qm[2] * fy)
        ty = sp * b[3] + cp * b[4] + (qm[2] * fx - qm[0] * fz)
        r_mbz[i, ms, 0] = -ty / fz
        r_mbz[i, ms, 1] = tx / fz
        prev = int(st_all[i, S_FFK])
        for j in range(nj):
            r_tau[i, ms, j] = tau[j]
        if prev >= 0:
            ps = prev % RING
            span = m - prev
            for mm in range(prev + 1, m):
                f = (mm - prev) / span
                for j in range(nj):
                    r_tau[i, mm % RING, j] = r_tau[i, ps, j] + f * (tau[j] - r_tau[i, ps, j])
                for c in range(2):
                    r_mbz[i, mm % RING, c] = r_mbz[i, ps, c] + f * (r_mbz[i, ms, c] - r_mbz[i, ps, c])
        st_all[i, S_FFK] = m


@njit(cache=True, parallel=True)
def advance_kernel(n_samples, n_full, robots, *args):
    """``_advance_robot`` for every robot in ``robots``, in parallel (prange)."""
    for t in prange(robots.shape[0]):
        _advance_robot(robots[t], n_samples, n_full, *args)


@njit(cache=True)
def advance_serial(n_samples, n_full, robots, *args):
    """``_advance_robot`` for every robot in ``robots`` in turn: one robot pays no thread launch."""
    for t in range(robots.shape[0]):
        _advance_robot(robots[t], n_samples, n_full, *args)


class OnlineGait:
    """Online references for ``num`` robots (module doc).

    ``reset(i, x, y, yaw)`` puts robot i standing with mid-feet at (x, y), heading ``yaw``, and makes
    ``lead`` samples; ``set_command`` sets (vx, vy, ωz) per robot; ``advance(n)`` makes n more
    samples for every robot. The rings hold the last ``RING`` samples: ``sample(name, k)`` reads
    robot-wise sample k (k ≤ frontier − 1; torques ≤ frontier − 3).
    """

    def __init__(
        self,
        num: int,
        params: GaitParams | None = None,
        model: dyn.Model | None = None,
        start_delay: float = 0.7,
        lead: int = 8,
        ff_stride: int = 4,
        ik_iterations: int = 1,
        command_rate: tuple[float, float, float] = (1.0, 1.0, 2.0),
    ) -> None:
        self.params = p = GaitParams.from_yaml() if params is None else params
        self.model = m = dyn.rh1_model() if model is None else model
        self.num = N = int(num)
        if N < 1:
            raise ValueError(f"num must be ≥ 1, got {num}")
        if not 0.0 <= start_delay <= 10.0:
            raise ValueError(f"start_delay must be within [0, 10] s, got {start_delay}")
        if lead < 4 + ff_stride - 1 or lead > RING // 2:
            raise ValueError(f"lead must be within [{4 + ff_stride - 1}, {RING // 2}] samples, got {lead}")
        self.lead = int(lead)
        dt = p.dt
        ctrl = PreviewController(dt, p.com_height, preview_time=p.preview_time)
        self.preview = ctrl
        Nh = ctrl.N
        S0 = np.zeros(Nh + 1)
        S1 = np.zeros(Nh + 1)
        S0[1:] = np.cumsum(ctrl.Gp)
        S1[1:] = np.cumsum(np.arange(1, Nh + 1) * ctrl.Gp)
        self._S0, self._S1 = S0, S1
        nd = round(p.t_double / dt)
        ns = round(p.t_single / dt)
        ns_min = round(p.min_t_single / dt)
        if abs(nd * dt - p.t_double) > 1e-9 or abs(ns * dt - p.t_single) > 1e-9:
            raise GaitConfigError(f"gait.t_single and gait.t_double must be multiples of gait.dt ({dt:g})")
        par = np.zeros(PR_SIZE)
        par[PR_DT], par[PR_W], par[PR_H] = dt, p.step_width, p.step_height
        par[PR_NS], par[PR_ND], par[PR_NSMIN] = ns, nd, ns_min
        par[PR_MAXL], par[PR_MAXS], par[PR_MAXT] = p.max_step_length, p.max_side_step, p.max_turn_per_step
        par[PR_DELAY] = round(start_delay / dt)
        par[PR_PROFILE] = 0.0 if p.swing_profile == "cycloid" else 1.0
        par[PR_ZC], par[PR_GI], par[PR_CZ] = p.com_height, ctrl.Gi, ctrl.C[2]
        par[PR_GX : PR_GX + 3] = ctrl.Gx
        par[PR_N], par[PR_STRIDE], par[PR_NITER], par[PR_CMD_EPS] = Nh, ff_stride, ik_iterations, 1e-9
        self.geometry = LegGeometry.from_model(m)
        self._geo = self.geometry.packed()
        self._q_nom = crouched_configuration(m)
        self._leg_cols = np.ascontiguousarray(self.geometry.joints.ravel(), dtype=np.int64)
        par[PR_JINV : PR_JINV + 9] = np.linalg.inv(self._com_jacobian()).ravel()
        par[PR_RATE : PR_RATE + 3] = command_rate
        self._par = par
        self._stand_offset = self._standing_offset()
        self.start_delay = float(start_delay)
        nq, nj = m.nq, m.njoints
        self.ph = np.zeros((N, P_SIZE))
        self.st = np.zeros((N, S_SIZE))
        self.command = np.zeros((N, 3))
        R = RING
        self.rings = {
            "com": np.zeros((N, R, 3)),
            "com_vel": np.zeros((N, R, 2)),
            "zmp": np.zeros((N, R, 2)),
            "cart_zmp": np.zeros((N, R, 2)),
            "zmp_ahead": np.zeros((N, R, len(AHEAD), 2)),
            "feet": np.zeros((N, R, 2, 4)),
            "contact": np.zeros((N, R, 2)),
            "phase": np.zeros((N, R)),
            "stance": np.zeros((N, R), dtype=np.int64),
            "q": np.zeros((N, R, nq)),
            "tau": np.zeros((N, R, nj)),
            "steps": np.zeros((N, R, 2, 3)),
            "stride": np.zeros((N, R)),
            "mb_zmp": np.zeros((N, R, 2)),
        }
        self._all = np.arange(N, dtype=np.int64)
        self._fid = (m.frame_id("l_sole"), m.frame_id("r_sole"))
        self._seg = np.zeros((N, N_SEG, 6))  # each robot's cached ZMP plan
        self._steps = np.zeros((N, 2, 3))

    # -- set-up --------------------------------------------------------------------------------------------
    def _standing_com(self, pel: Array) -> Array:
        """Whole-body COG with the pelvis level at ``pel`` over the standing feet (mid-feet at the origin,
        heading +x), by the closed-form legs and the cheap COG."""
        g, w = self._geo, self.params.step_width
        q = np.zeros(12)
        work = np.zeros((3, 3, 3))
        for side in range(2):
            sole = np.array([0.0, (0.5 if side == 0 else -0.5) * w, 0.0])
            leg_ik(g, side, pel, np.eye(3), sole, np.eye(3), q, 6 * side, work)
        out = np.zeros(3)
        legs_com(g, pel, np.eye(3), q, out, work)
        return out

    def _com_jacobian(self) -> Array:
        """∂COG/∂(pelvis position) with the soles fixed, by central differences at the standing pose."""
        p = self.params
        pel0 = np.array([0.0, 0.0, p.com_height])
        # find a pelvis height whose COG is at com_height, then differentiate there
        for _ in range(20):
            pel0[2] += p.com_height - self._standing_com(pel0)[2]
        J = np.zeros((3, 3))
        h = 1e-6
        for c in range(3):
            d = np.zeros(3)
            d[c] = h
            J[:, c] = (self._standing_com(pel0 + d) - self._standing_com(pel0 - d)) / (2 * h)
        return J

    def validate_command(self, command: Array, name: str = "command") -> Array:
        """``command`` as an (N, 3) float array, or a ValueError naming the problem: shape, NaN, or a
        value beyond what the legs reach at the shortest step period (``max_speed``)."""
        c = np.asarray(command, dtype=float)
        if c.shape == (3,):
            c = np.broadcast_to(c, (self.num, 3))
        if c.shape != (self.num, 3):
            raise ValueError(f"{name} must have shape (3,) or ({self.num}, 3), got {c.shape}")
        if not np.all(np.isfinite(c)):
            raise ValueError(f"{name} contains NaN or inf")
        top = self.max_speed
        for j, label in enumerate(("vx", "vy", "wz")):
            worst = float(np.abs(c[:, j]).max())
            if worst > top[j] + 1e-12:
                unit = "rad/s" if j == 2 else "m/s"
                raise ValueError(
                    f"{name} {label} = {worst:g} {unit} is out of range: the legs reach ±{top[j]:.4g} {unit} "
                    f"(gait.{('max_step_length', 'max_side_step', 'max_turn_per_step')[j]} over the shortest step, "
                    f"gait.min_t_single + gait.t_double)"
                )
        self.check_reach(c, name)
        return np.ascontiguousarray(c)

    @property
    def max_speed(self) -> Array:
        """(vx, vy, ωz) limits: the step limits over the shortest step period."""
        p = self.params
        T = round(p.min_t_single / p.dt) * p.dt + p.t_double
        return np.array([p.max_step_length / T, p.max_side_step / (2.0 * T), p.max_turn_per_step / T])

    def check_reach(self, command: Array, name: str = "command") -> None:
        """Raise ValueError if a combined (vx, vy, ωz) needs a step beyond the limits at the shortest period
        (the outer foot of a turn: (|vx| + step_width/2·|ωz|) T ≤ max_step_length)."""
        p = self.params
        T = round(p.min_t_single / p.dt) * p.dt + p.t_double
        c = np.atleast_2d(command)
        reach = (np.abs(c[:, 0]) + 0.5 * p.step_width * np.abs(c[:, 2])) * T
        if np.any(reach > p.max_step_length + 1e-12):
            j = int(np.argmax(reach))
            raise ValueError(
                f"{name} (vx, wz) = ({c[j, 0]:g}, {c[j, 2]:g}) is out of range: the outer foot would step "
                f"{reach[j]:.4g} m per step at the shortest period {T:g} s, beyond gait.max_step_length = "
                f"{p.max_step_length:g} m"
            )

    # -- use -------------------------------------------------------------------------------------------------
    def set_command(self, command: Array, robots: NDArray | None = None) -> None:
        """Set (vx, vy, ωz) (heading frame) for every robot, or for ``robots``; validated."""
        if robots is None:
            self.command[:] = self.validate_command(command)
        else:
            idx = np.atleast_1d(np.asarray(robots, dtype=np.int64))
            c = np.asarray(command, dtype=float)
            c = np.broadcast_to(c, (len(idx), 3)) if c.shape == (3,) else c
            if c.shape != (len(idx), 3):
                raise ValueError(f"command must have shape (3,) or ({len(idx)}, 3), got {c.shape}")
            full = self.command.copy()
            full[idx] = c
            self.command[:] = self.validate_command(full)

    def set_step_offset(self, offset: Array, robots: NDArray | None = None) -> None:
        """Move the next step each robot commits by ``offset`` (x, y) world-frame metres (capture-point
        stepping, module doc item 1), within the step limits; the commit uses it up. (N, 2) or, with
        ``robots``, (len(robots), 2) or (2,)."""
        idx = self._all if robots is None else np.atleast_1d(np.asarray(robots, dtype=np.int64))
        o = np.asarray(offset, dtype=float)
        o = np.broadcast_to(o, (len(idx), 2)) if o.shape == (2,) else o
        if o.shape != (len(idx), 2):
            raise ValueError(f"offset must have shape (2,) or ({len(idx)}, 2), got {o.shape}")
        if not np.isfinite(o).all():
            raise ValueError(f"offset must be finite, got {o[~np.isfinite(o).all(axis=1)].tolist()}")
        self.ph[idx, P_OFF : P_OFF + 2] = o

    def reset(self, i: int, x: float = 0.0, y: float = 0.0, yaw: float = 0.0, command: Array | None = None) -> None:
        """Robot i standing, mid-feet at (x, y) with heading ``yaw``, the cart at rest above it; then
        ``lead`` samples are made so that sample 0 and its look-ahead exist."""
        p = self.params
        w = p.step_width
        ph = self.ph[i]
        ph[:] = 0.0
        ph[P_MODE], ph[P_K0], ph[P_K1] = STAND, 0.0, INF
        n = np.array([-np.sin(yaw), np.cos(yaw)])
        ph[P_FEET : P_FEET + 3] = [x + 0.5 * w * n[0], y + 0.5 * w * n[1], yaw]
        ph[P_FEET + 3 : P_FEET + 6] = [x - 0.5 * w * n[0], y - 0.5 * w * n[1], yaw]
        st = self.st[i]
        st[:] = 0.0
        st[S_ORIG], st[S_ORIG + 1] = x, y
        st[S_FFK] = -1.0
        st[S_PLAN_END] = -1.0
        # the IK's first warm start: the standing pose's pelvis − COG offset, turned to the heading
        c, s_ = np.cos(yaw), np.sin(yaw)
        off = self._stand_offset
        st[S_OFF : S_OFF + 3] = [c * off[0] - s_ * off[1], s_ * off[0] + c * off[1], off[2]]
        self.command[i] = 0.0 if command is None else self.validate_command(np.asarray(command, float))[0]
        for ring in self.rings.values():
            ring[i] = 0.0
        self._advance(self.lead, np.array([i], dtype=np.int64))

    def _standing_offset(self) -> Array:
        """The pelvis − COG offset (heading frame) of the standing pose, by Newton steps on the cheap COG."""
        com_ref = np.array([0.0, 0.0, self.params.com_height])
        off = np.zeros(3)
        Jinv = self._par[PR_JINV : PR_JINV + 9].reshape(3, 3)
        for _ in range(30):
            off += Jinv @ (com_ref - self._standing_com(com_ref + off))
        return off

    def advance(self, n: int) -> None:
        """``n`` more samples for every robot (one compiled call, robots in parallel)."""
        self._advance(int(n), self._all)

    def fast_forward(self, i: int, n: int) -> None:
        """Robot i's next ``n`` samples, its plan, preview and feet exact, but joints and torques only for the
        last ``FULL_TAIL`` (enough for everything the rings are read for afterwards): reference state
        initialisation at a time into the walk costs a fifth of making every sample."""
        self._advance(int(n), np.array([i], dtype=np.int64), full=min(int(n), FULL_TAIL))

    def _advance(self, n: int, robots: NDArray, full: int | None = None) -> None:
        m = self.model
        r = self.rings
        (advance_serial if len(robots) == 1 else advance_kernel)(
            n,
            n if full is None else full,
            robots,
            self.ph,
            self.st,
            self.command,
            self._par,
            self._S0,
            self._S1,
            self._geo,
            self._q_nom,
            self._leg_cols,
            m.topology,
            m.body_kin,
            m.gravity,
            m.twist_home,
            m.home_pose,
            m.frame_parent,
            m.frame_placement,
            self._fid[0],
            self._fid[1],
            self._seg,
            self._steps,
            r["com"],
            r["com_vel"],
            r["zmp"],
            r["cart_zmp"],
            r["zmp_ahead"],
            r["feet"],
            r["contact"],
            r["phase"],
            r["stance"],
            r["q"],
            r["tau"],
            r["steps"],
            r["stride"],
            r["mb_zmp"],
        )
        if self.st[:, S_BAD].any():
            bad = robots[self.st[robots, S_BAD] > 0]
            raise GaitConfigError(
                f"online gait: the soles of robot(s) {bad.tolist()} went out of the legs' reach under command(s) "
                f"{self.command[bad].tolist()}; the step limits gait.max_step_length = {self.params.max_step_length}, "
                f"gait.max_side_step = {self.params.max_side_step} are too large for this robot"
            )

    @property
    def frontier(self) -> NDArray:
        """(N,) the next sample each robot will make."""
        return self.st[:, S_K].astype(np.int64)

    @property
    def ik_residual(self) -> Array:
        """(N,) the last sample's whole-body COG error of the IK (m)."""
        return self.st[:, S_RES].copy()

    def sample(self, name: str, k: NDArray | int, robots: NDArray | None = None) -> Array:
        """Ring ``name`` at sample(s) k of every robot (or of ``robots``); k must still be in the ring."""
        idx = self._all if robots is None else np.asarray(robots, dtype=np.int64)
        kk = np.broadcast_to(np.asarray(k, dtype=np.int64), idx.shape)
        front = self.st[idx, S_K]
        if np.any(kk >= front) or np.any(kk < front - RING):
            raise IndexError(f"sample {kk.tolist()} is not in the ring (frontier {front.tolist()}, {RING} kept)")
        return self.rings[name][idx, kk % RING]


__all__ = ["AHEAD", "RING", "OnlineGait"]
