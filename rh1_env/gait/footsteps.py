"""Footstep plan, ZMP reference and swing-foot trajectories of a ZMP walking pattern.

The pattern is Kajita's (Kajita et al., "Biped walking pattern generation by using preview control
of Zero-Moment Point", ICRA 2003): the feet are placed on a path, the reference ZMP sits
at the centre of the support sole during single support and moves linearly to the next support
sole during double support; the centre of gravity (COG) is then made by preview control
(:mod:`rh1_env.gait.preview`).

Geometry (world frame, z up, x forward, y left; yaw about z, unwrapped). The mid-path starts at
(``x0``, ``y0``) with heading ``yaw0``; its points P_i, headings θ_i are

    θ_i = θ_{i-1} + δ,    P_i = P_{i-1} + L·(cos(θ_{i-1} + δ/2), sin(θ_{i-1} + δ/2)),

with L = ``step_length``, δ = ``turn_per_step``: the points lie on a circular arc (chord length L,
heading tangent to the arc at P_i), a straight line when δ = 0 and a turn in place when L = 0.
Step i (1 … n) puts one sole at P_i ± (w/2)·(−sin θ_i, cos θ_i) (+ left, − right, w =
``step_width``) with yaw θ_i; the swinging foot alternates, starting with ``first_swing``. The
closing step n+1 puts the trailing foot at P_n beside the leading one (same yaw, side by side).

Timing (t = 0 at the start): ``t_start`` standstill with the ZMP at mid-feet, one double support
``t_double`` shifting the ZMP onto the first stance foot, then for each of the n+1 steps a single
support ``t_single`` followed by a double support ``t_double`` (after the closing step it returns
the ZMP to mid-feet), then ``t_end`` standstill. Intervals are half-open [start, end): the sample at
lift-off time belongs to single support (swing at τ = 0, still on the floor but flagged off
contact), the sample at landing time to double support.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .params import GaitParams

__all__ = ["Footstep", "FootstepPlan", "convex_hull", "foot_corners", "plan_footsteps", "points_in_convex_polygon"]

# phase codes
DOUBLE_SUPPORT = 0
LEFT_STANCE = 1  # left foot on the floor, right foot swinging
RIGHT_STANCE = 2  # right foot on the floor, left foot swinging


@dataclass(frozen=True)
class Footstep:
    """Pose of a sole frame on the floor (x, y in m, yaw in rad) and the time it is placed (s).

    The two feet of the initial stance have ``t_land = 0``.
    """

    side: str
    x: float
    y: float
    yaw: float
    t_land: float

    @property
    def xy(self) -> np.ndarray:
        """Sole centre (2,)."""
        return np.array([self.x, self.y])

    @property
    def pose(self) -> np.ndarray:
        """(x, y, yaw) (3,)."""
        return np.array([self.x, self.y, self.yaw])


# ---------------------------------------------------------------------------------------------------------------
# geometry helpers


def foot_corners(x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
    """Corners (4, 2), counter-clockwise, of a length × width rectangle centred at (x, y), rotated by yaw."""
    c, s = np.cos(yaw), np.sin(yaw)
    hl, hw = 0.5 * length, 0.5 * width
    local = np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]])
    rot = np.array([[c, -s], [s, c]])
    return local @ rot.T + np.array([x, y])


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (M, 2) of planar points, counter-clockwise, without collinear vertices.

    Andrew's monotone-chain algorithm (A. M. Andrew, Inf. Process. Lett. 9(5), 1979).
    """
    pts = np.unique(np.asarray(points, dtype=float).reshape(-1, 2), axis=0)  # sorted by x, then y
    if len(pts) <= 2:
        return pts

    def cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))

    lower: list[np.ndarray] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0.0:
            lower.pop()
        lower.append(p)
    upper: list[np.ndarray] = []
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0.0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def points_in_convex_polygon(points: np.ndarray, polygon: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """(P,) bool: which points lie inside or on a counter-clockwise convex polygon (M, 2).

    Half-plane test with the signed distance of each point to each edge line,
    d = (e × (p − v)) / |e| ≥ −tol (tol in metres), so the result does not depend on edge lengths.
    A polygon with fewer than 3 vertices contains nothing.
    """
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    poly = np.asarray(polygon, dtype=float)
    if len(poly) < 3:
        return np.zeros(len(pts), dtype=bool)
    edges = np.roll(poly, -1, axis=0) - poly  # (M, 2)
    lengths = np.linalg.norm(edges, axis=1)
    rel = pts[:, None, :] - poly[None, :, :]  # (P, M, 2)
    dist = (edges[None, :, 0] * rel[..., 1] - edges[None, :, 1] * rel[..., 0]) / lengths[None, :]
    return np.all(dist >= -tol, axis=1)


# ---------------------------------------------------------------------------------------------------------------
# swing profiles: s(τ) for the horizontal position and yaw, h(τ) for the height (peak 1), with derivatives d/dτ


def _profile(name: str, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(s, ds/dτ, h, dh/dτ) of a swing profile at τ ∈ [0, 1]; s(0) = 0, s(1) = 1, h(0) = h(1) = 0, max h = 1.

    cycloid: s = τ − sin(2πτ)/(2π), h = (1 − cos 2πτ)/2.
    quintic: s = q(τ) with q(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (zero velocity and acceleration at both ends);
    h = q(2τ) rising over the first half and q(2 − 2τ) falling over the second (a quintic-blend bump).
    """
    if name == "cycloid":
        w = 2.0 * np.pi * tau
        s = tau - np.sin(w) / (2.0 * np.pi)
        ds = 1.0 - np.cos(w)
        h = 0.5 * (1.0 - np.cos(w))
        dh = np.pi * np.sin(w)
        return s, ds, h, dh
    if name == "quintic":

        def q(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            return u**3 * (10.0 + u * (-15.0 + 6.0 * u)), 30.0 * u**2 * (1.0 - u) ** 2

        s, ds = q(tau)
        rising = tau < 0.5
        u = np.where(rising, 2.0 * tau, 2.0 - 2.0 * tau)
        h, dq = q(u)
        dh = np.where(rising, 2.0 * dq, -2.0 * dq)
        return s, ds, h, dh
    raise ValueError(f"unknown swing profile {name!r}")


# ---------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FootstepPlan:
    """A planned walk: footsteps and, on the time grid t = k·dt (k = 0 … T−1), the ZMP reference and feet.

    Arrays (read-only): ``t`` (T,); ``zmp_ref`` (T, 2) world x, y; ``left``, ``right`` (T, 4) sole-frame
    [x, y, z, yaw] (z = 0 on the floor); ``left_vel``, ``right_vel`` (T, 4) their exact time derivatives;
    ``contact`` (T, 2) bool (left, right on the floor); ``phase`` (T,) int (0 double support, 1 left
    stance / right swing, 2 right stance / left swing); ``step_index`` (T,) int: 0 before the first
    lift-off, i during the single support of step i and the double support after it (i = 1 … n_steps + 1,
    the last being the closing step; its target is ``footsteps[i + 1]``). ``footsteps`` holds the initial
    left and right feet, then the n_steps + 1 placed ones in order. ``duration`` is the gait length (s);
    the grid covers [0, duration].
    """

    params: GaitParams
    footsteps: tuple[Footstep, ...]
    t: np.ndarray
    zmp_ref: np.ndarray
    left: np.ndarray
    right: np.ndarray
    left_vel: np.ndarray
    right_vel: np.ndarray
    contact: np.ndarray
    phase: np.ndarray
    step_index: np.ndarray
    duration: float

    @property
    def n_samples(self) -> int:
        """T, the number of samples."""
        return len(self.t)

    @property
    def dt(self) -> float:
        return self.params.dt

    def feet_in_contact(self, k: int) -> list[np.ndarray]:
        """Sole poses [x, y, z, yaw] of the feet on the floor at sample k."""
        return [foot[k] for foot, on in zip((self.left, self.right), self.contact[k], strict=True) if on]

    def support_polygon(self, k: int) -> np.ndarray:
        """Support polygon (M, 2), counter-clockwise, at sample k.

        The convex hull of the foot rectangles (foot_length × foot_width, centred on the sole frame and
        rotated by its yaw) of the feet in contact; (0, 2) if none is.
        """
        p = self.params
        corners = [foot_corners(f[0], f[1], f[3], p.foot_length, p.foot_width) for f in self.feet_in_contact(k)]
        if not corners:
            return np.zeros((0, 2))
        return convex_hull(np.vstack(corners))

    def zmp_in_support(self, points: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        """(T,) bool: whether points[k] (T, 2) lies in (or on, within tol m) the support polygon at sample k."""
        pts = np.asarray(points, dtype=float)
        if pts.shape != (self.n_samples, 2):
            raise ValueError(f"points must have shape ({self.n_samples}, 2), got {pts.shape}")
        out = np.zeros(self.n_samples, dtype=bool)
        # The polygon changes only when the contact set or a supporting foot's pose changes: test per run.
        key = np.concatenate(
            [
                self.contact.astype(float),
                np.where(self.contact[:, :1], self.left[:, [0, 1, 3]], np.nan),
                np.where(self.contact[:, 1:], self.right[:, [0, 1, 3]], np.nan),
            ],
            axis=1,
        )
        same = np.all((key[1:] == key[:-1]) | (np.isnan(key[1:]) & np.isnan(key[:-1])), axis=1)
        starts = np.concatenate([[0], np.flatnonzero(~same) + 1, [self.n_samples]])
        for a, b in itertools.pairwise(starts):
            out[a:b] = points_in_convex_polygon(pts[a:b], self.support_polygon(int(a)), tol)
        return out


def _side_sign(side: str) -> float:
    return 1.0 if side == "left" else -1.0


def _other(side: str) -> str:
    return "right" if side == "left" else "left"


def _place(mid: np.ndarray, heading: float, side: str, width: float, t_land: float) -> Footstep:
    off = 0.5 * width * _side_sign(side)
    return Footstep(
        side=side,
        x=float(mid[0] - off * np.sin(heading)),
        y=float(mid[1] + off * np.cos(heading)),
        yaw=float(heading),
        t_land=float(t_land),
    )


def plan_footsteps(p: GaitParams) -> FootstepPlan:
    """Plan footsteps, the ZMP reference and the swing-foot trajectories of a walk (see the module docstring).

    ZMP reference (the pattern of Kajita et al. 2003): at mid-feet during the start standstill, a linear
    shift to the first stance sole centre during the first double support, at the stance sole centre
    during each single support, linear from the old to the new stance sole during each double support,
    linear back to mid-feet over the last double support and at mid-feet during the end standstill.
    Swing foot: horizontal position and yaw follow the profile s(τ), height ``step_height``·h(τ)
    (see ``_profile``), τ = (t − t_lift)/t_single; zero velocity at lift-off and landing.
    """
    L, dlt, w = p.step_length, p.turn_per_step, p.step_width
    period = p.step_period

    # ---- footsteps on the mid-path
    mid = np.array([p.x0, p.y0], dtype=float)
    heading = p.yaw0
    feet: dict[str, Footstep] = {s: _place(mid, heading, s, w, 0.0) for s in ("left", "right")}
    steps: list[Footstep] = [feet["left"], feet["right"]]
    t_first_lift = p.t_start + p.t_double
    side = p.first_swing
    for i in range(1, p.n_steps + 1):
        chord = heading + 0.5 * dlt
        mid = mid + L * np.array([np.cos(chord), np.sin(chord)])
        heading = heading + dlt
        steps.append(_place(mid, heading, side, w, t_first_lift + (i - 1) * period + p.t_single))
        side = _other(side)
    # closing step: the trailing foot lands beside the leading one
    steps.append(_place(mid, heading, side, w, t_first_lift + p.n_steps * period + p.t_single))

    # ---- segments [t0, t1) on the time line
    # Each entry: (t0, kind, data); kind "hold" (ZMP constant), "shift" (ZMP linear a → b), "swing".
    n_total = p.n_steps + 1
    initial_mid = 0.5 * (steps[0].xy + steps[1].xy)
    final_mid = 0.5 * (steps[-1].xy + steps[-2].xy)
    seg_t0: list[float] = [0.0]
    seg: list[tuple] = [("hold", initial_mid, 0)]
    first_stance = steps[1] if p.first_swing == "left" else steps[0]
    seg_t0.append(p.t_start)
    seg.append(("shift", initial_mid, first_stance.xy, 0))
    current = {"left": steps[0], "right": steps[1]}
    for i in range(1, n_total + 1):
        target = steps[i + 1]
        swing_side = target.side
        stance = current[_other(swing_side)]
        t_lift = t_first_lift + (i - 1) * period
        seg_t0.append(t_lift)
        seg.append(("swing", stance, current[swing_side], target, i))
        current[swing_side] = target
        seg_t0.append(t_lift + p.t_single)
        next_zmp = target.xy if i < n_total else final_mid
        seg.append(("shift", stance.xy, next_zmp, i))
    seg_t0.append(t_first_lift + n_total * period)
    seg.append(("hold", final_mid, n_total))
    duration = seg_t0[-1] + p.t_end

    # ---- time grid
    n_samples = int(np.ceil(duration / p.dt - 1e-9)) + 1
    t = np.arange(n_samples) * p.dt
    starts = np.asarray(seg_t0)
    seg_of = np.clip(np.searchsorted(starts, t + 1e-9 * p.dt, side="right") - 1, 0, len(seg) - 1)
    seg_end = np.append(starts[1:], np.inf)

    zmp = np.zeros((n_samples, 2))
    left = np.zeros((n_samples, 4))
    right = np.zeros((n_samples, 4))
    left_vel = np.zeros((n_samples, 4))
    right_vel = np.zeros((n_samples, 4))
    contact = np.ones((n_samples, 2), dtype=bool)
    phase = np.zeros(n_samples, dtype=np.int64)
    step_index = np.zeros(n_samples, dtype=np.int64)
    pos = {"left": left, "right": right}
    vel = {"left": left_vel, "right": right_vel}
    col = {"left": 0, "right": 1}

    def put_static(rows: np.ndarray, foot: Footstep) -> None:
        pos[foot.side][rows] = [foot.x, foot.y, 0.0, foot.yaw]

    current = {"left": steps[0], "right": steps[1]}
    for j, item in enumerate(seg):
        rows = np.flatnonzero(seg_of == j)
        tt = t[rows]
        kind, i = item[0], item[-1]
        step_index[rows] = i
        if kind == "hold":
            zmp[rows] = item[1]
            put_static(rows, current["left"])
            put_static(rows, current["right"])
        elif kind == "shift":
            a, b = item[1], item[2]
            lam = np.clip((tt - starts[j]) / (seg_end[j] - starts[j]), 0.0, 1.0)
            zmp[rows] = a + lam[:, None] * (b - a)
            put_static(rows, current["left"])
            put_static(rows, current["right"])
        else:  # swing of `land.side` from `lift` to `land`, standing on `stance`
            stance, lift, land = item[1], item[2], item[3]
            zmp[rows] = stance.xy
            put_static(rows, stance)
            tau = np.clip((tt - starts[j]) / p.t_single, 0.0, 1.0)
            s, ds, h, dh = _profile(p.swing_profile, tau)
            d = land.pose - lift.pose  # (Δx, Δy, Δyaw)
            rate = 1.0 / p.t_single
            sw, sv = pos[land.side], vel[land.side]
            sw[rows, 0] = lift.x + s * d[0]
            sw[rows, 1] = lift.y + s * d[1]
            sw[rows, 2] = p.step_height * h
            sw[rows, 3] = lift.yaw + s * d[2]
            sv[rows, 0] = ds * d[0] * rate
            sv[rows, 1] = ds * d[1] * rate
            sv[rows, 2] = p.step_height * dh * rate
            sv[rows, 3] = ds * d[2] * rate
            contact[rows, col[land.side]] = False
            phase[rows] = LEFT_STANCE if stance.side == "left" else RIGHT_STANCE
            current[land.side] = land

    arrays = (t, zmp, left, right, left_vel, right_vel, contact, phase, step_index)
    for a in arrays:
        a.setflags(write=False)
    return FootstepPlan(
        params=p,
        footsteps=tuple(steps),
        t=t,
        zmp_ref=zmp,
        left=left,
        right=right,
        left_vel=left_vel,
        right_vel=right_vel,
        contact=contact,
        phase=phase,
        step_index=step_index,
        duration=float(duration),
    )
