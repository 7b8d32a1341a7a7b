"""Gait planning: parameters, footsteps, ZMP reference, swing feet and cart-table preview control.

Oracles are independent of the code under test: published preview gains (Kajita et al. 2003 setting,
numbers in the project's design notes), closed-form geometry of the footstep path, scipy's ConvexHull / Delaunay for
the support polygons, scipy's zero-order-hold discretisation for the cart-table model, and finite
differences for the analytic velocities.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.signal
import yaml
from scipy.spatial import ConvexHull, Delaunay

from rh1_env.gait import (
    CartTable,
    Footstep,
    FootstepPlan,
    GaitConfigError,
    GaitParams,
    PreviewController,
    plan_footsteps,
    preview_com,
)
from rh1_env.gait.footsteps import points_in_convex_polygon
from rh1_env.gait.params import DEFAULT_GAIT_YAML
from rh1_env.gait.preview import cart_table_matrices

DEFAULT = GaitParams()


@pytest.fixture(scope="module")
def plan() -> FootstepPlan:
    return plan_footsteps(DEFAULT)


@pytest.fixture(scope="module")
def cart(plan: FootstepPlan) -> CartTable:
    return preview_com(plan)


PLANS = {
    "straight": DEFAULT,
    "left_first": DEFAULT.replace(first_swing="left", n_steps=7),
    "quintic": DEFAULT.replace(swing_profile="quintic", n_steps=6),
    "turn_left": DEFAULT.replace(n_steps=9, turn_per_step=math.pi / 2 / 9, step_length=0.1),
    "turn_right": DEFAULT.replace(n_steps=8, turn_per_step=-0.15, step_length=0.12, first_swing="left"),
    "turn_in_place": DEFAULT.replace(n_steps=9, turn_per_step=math.pi / 2 / 9, step_length=0.0),
    "backwards": DEFAULT.replace(n_steps=4, step_length=-0.08),
    "offset_start": DEFAULT.replace(n_steps=5, x0=1.5, y0=-2.0, yaw0=2.5, turn_per_step=0.1),
    "one_step": DEFAULT.replace(n_steps=1, t_start=0.0, t_end=0.0),
}


@pytest.fixture(scope="module", params=sorted(PLANS))
def any_plan(request: pytest.FixtureRequest) -> FootstepPlan:
    return plan_footsteps(PLANS[request.param])


def _swing_runs(plan: FootstepPlan) -> list[tuple[int, int, str]]:
    """(first, last + 1, side) sample ranges of each single support; the swinging side."""
    ss = plan.phase != 0
    edges = np.flatnonzero(np.diff(np.concatenate([[0], ss.astype(int), [0]])))
    runs = []
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        runs.append((int(a), int(b), "right" if plan.phase[a] == 1 else "left"))
    return runs


def _mid_path_point(f: Footstep, width: float) -> np.ndarray:
    """The mid-path point a sole was placed around: undo the ±width/2 lateral offset."""
    sign = 1.0 if f.side == "left" else -1.0
    return np.array([f.x + sign * 0.5 * width * math.sin(f.yaw), f.y - sign * 0.5 * width * math.cos(f.yaw)])


# ------------------------------------------------------------------------------------------------- preview gains


def test_preview_gains_match_published_values() -> None:
    ctrl = PreviewController(dt=0.005, com_height=0.814, g=9.8, preview_time=1.6, Qe=1.0, Qx=0.0, R=1e-6)
    print(f"Gi = {ctrl.Gi:.6g}, Gx = {ctrl.Gx}, sum Gp = {ctrl.Gp.sum():.6g}")
    assert ctrl.Gi == pytest.approx(618.56, rel=1e-3)
    np.testing.assert_allclose(ctrl.Gx, [72738.0, 21566.0, 177.1], rtol=1e-3)
    assert ctrl.Gp.shape == (320,)
    assert ctrl.Gp[0] == pytest.approx(-ctrl.Gi, rel=1e-12)
    assert np.all(ctrl.Gp < 0.0)  # Kajita's sign convention
    peak = np.abs(ctrl.Gp).max()
    assert abs(ctrl.Gp[-1]) < 0.005 * peak  # decayed by 1.6 s
    # Finite horizon: the sum misses only the decayed tail; long horizon: Σ Gp = −Gx[0].
    assert ctrl.Gp.sum() == pytest.approx(-ctrl.Gx[0], rel=1e-2)
    long = PreviewController(dt=0.005, com_height=0.814, g=9.8, preview_time=10.0)
    assert long.Gp.sum() == pytest.approx(-long.Gx[0], rel=1e-6)
    np.testing.assert_allclose(long.Gp[:320], ctrl.Gp, rtol=1e-9, atol=1e-9 * peak)


def test_cart_table_matrices_are_exact_zoh_discretisation() -> None:
    dt, zc, g = 0.005, 0.66, 9.81
    A, B, C = cart_table_matrices(dt, zc, g)
    Ac = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    Bc = np.array([[0.0], [0.0], [1.0]])
    Ad, Bd, *_ = scipy.signal.cont2discrete((Ac, Bc, np.eye(3), np.zeros((3, 1))), dt, method="zoh")
    np.testing.assert_allclose(A, Ad, atol=1e-15)
    np.testing.assert_allclose(B, Bd[:, 0], atol=1e-15)
    np.testing.assert_allclose(C, [1.0, 0.0, -zc / g])


# --------------------------------------------------------------------------------------------- preview tracking


def test_cart_table_zmp_tracks_reference(plan: FootstepPlan, cart: CartTable) -> None:
    err = np.linalg.norm(cart.zmp - plan.zmp_ref, axis=1)
    rms = float(np.sqrt(np.mean(err**2)))
    print(f"ZMP tracking: max {err.max() * 1e3:.3f} mm, RMS {rms * 1e3:.3f} mm over {plan.n_samples} samples")
    assert err.max() <= 0.01
    assert rms <= 0.003
    assert np.all(plan.zmp_in_support(cart.zmp))


def test_cart_table_trajectory_obeys_the_model(plan: FootstepPlan, cart: CartTable) -> None:
    p, dt = plan.params, plan.params.dt
    for a in (cart.com, cart.com_vel, cart.com_acc, cart.zmp):
        assert a.shape == (plan.n_samples, 2)
    np.testing.assert_allclose(cart.zmp, cart.com - p.com_height / 9.81 * cart.com_acc, atol=1e-12)
    # Finite differences of the COG reproduce its velocity and acceleration (piecewise-cubic COG).
    c = cart.com
    np.testing.assert_allclose((c[2:] - c[:-2]) / (2 * dt), cart.com_vel[1:-1], atol=1e-4)
    # Piecewise-constant jerk j_k = (c̈_{k+1} − c̈_k)/dt integrates exactly (Taylor series of a cubic).
    v, a = cart.com_vel, cart.com_acc
    jerk = np.diff(a, axis=0) / dt
    np.testing.assert_allclose(c[1:], c[:-1] + v[:-1] * dt + a[:-1] * dt**2 / 2 + jerk * dt**3 / 6, atol=1e-12)
    np.testing.assert_allclose(v[1:], v[:-1] + 0.5 * (a[:-1] + a[1:]) * dt, atol=1e-12)
    # Starts at rest above mid-feet; ends near the final mid-feet.
    np.testing.assert_allclose(c[0], plan.zmp_ref[0], atol=1e-12)
    np.testing.assert_allclose(cart.com_vel[0], 0.0, atol=1e-12)
    np.testing.assert_allclose(c[-1], plan.zmp_ref[-1], atol=2e-3)
    assert np.abs(cart.com_vel[-1]).max() < 5e-3


def test_preview_is_translation_invariant_and_holds_the_end() -> None:
    ctrl = PreviewController(dt=0.01, com_height=0.66, preview_time=1.0)
    t = np.arange(300) * 0.01
    ref = np.stack([np.where(t > 0.8, 0.1, 0.0), np.where(t > 1.2, -0.05, 0.0)], axis=1)
    base = ctrl.run(ref)
    shift = np.array([5.0, -3.0])
    moved = ctrl.run(ref + shift)
    np.testing.assert_allclose(moved.com, base.com + shift, atol=1e-9)
    np.testing.assert_allclose(moved.com_acc, base.com_acc, atol=1e-9)
    # The last preview window sees the reference held at its final value.
    np.testing.assert_allclose(ctrl.preview_terms(ref)[-1], ctrl.Gp.sum() * ref[-1], rtol=1e-12)
    # A given initial state is used as is.
    x0 = np.array([[0.02, -0.01], [0.0, 0.0], [0.0, 0.0]])
    out = ctrl.run(ref, x0=x0)
    np.testing.assert_allclose(out.com[0], x0[0])
    with pytest.raises(ValueError, match="x0"):
        ctrl.run(ref, x0=np.zeros(3))
    with pytest.raises(ValueError, match="zmp_ref"):
        ctrl.run(np.zeros((10, 3)))


# ------------------------------------------------------------------------------------------------------ footsteps


@pytest.mark.parametrize("first", ["left", "right"])
def test_footstep_count_alternation_and_times(first: str) -> None:
    p = DEFAULT.replace(first_swing=first, n_steps=6)
    plan = plan_footsteps(p)
    fs = plan.footsteps
    assert len(fs) == p.n_steps + 3
    assert (fs[0].side, fs[1].side) == ("left", "right")
    assert fs[0].t_land == fs[1].t_land == 0.0
    other = "right" if first == "left" else "left"
    assert [f.side for f in fs[2:]] == [first if i % 2 == 0 else other for i in range(p.n_steps + 1)]
    first_lift = p.t_start + p.t_double
    for i, f in enumerate(fs[2:], start=1):
        assert f.t_land == pytest.approx(first_lift + (i - 1) * (p.t_single + p.t_double) + p.t_single)
        # the sole touches down at t_land: contact starts at the first sample at or after it
        k = int(np.searchsorted(plan.t, f.t_land - 1e-9))
        col = 0 if f.side == "left" else 1
        assert plan.contact[k, col] and not plan.contact[k - 1, col]
        pose = (plan.left if f.side == "left" else plan.right)[k]
        np.testing.assert_allclose(pose, [f.x, f.y, 0.0, f.yaw], atol=1e-12)
    expected = p.t_start + p.t_double + (p.n_steps + 1) * (p.t_single + p.t_double) + p.t_end
    assert plan.duration == pytest.approx(expected)
    assert plan.t[0] == 0.0 and plan.t[-1] >= plan.duration - 1e-9
    np.testing.assert_allclose(np.diff(plan.t), p.dt)


def test_straight_walk_positions(plan: FootstepPlan) -> None:
    p = plan.params
    fs = plan.footsteps
    for f in fs[:2]:
        assert (f.x, f.yaw) == (0.0, 0.0)
    for i, f in enumerate(fs[2:-1], start=1):
        assert f.side == ("right" if i % 2 else "left")
        assert f.x == pytest.approx(i * p.step_length)
        assert f.y == pytest.approx(0.5 * p.step_width if f.side == "left" else -0.5 * p.step_width)
        assert f.yaw == 0.0
    last, closing = fs[-2], fs[-1]
    assert closing.side != last.side
    assert closing.x == pytest.approx(last.x) == pytest.approx(p.n_steps * p.step_length)
    assert abs(closing.y - last.y) == pytest.approx(p.step_width)
    speed = p.step_length / (p.t_single + p.t_double)
    assert speed <= 0.19  # Rh-1's top walking speed


@pytest.mark.parametrize("name", ["turn_left", "turn_right", "turn_in_place", "offset_start", "backwards"])
def test_path_step_length_and_turn(name: str) -> None:
    p = PLANS[name]
    fs = plan_footsteps(p).footsteps
    mids = [_mid_path_point(f, p.step_width) for f in fs]
    np.testing.assert_allclose(mids[0], [p.x0, p.y0], atol=1e-12)
    np.testing.assert_allclose(mids[1], [p.x0, p.y0], atol=1e-12)
    for i in range(2, len(fs) - 1):
        prev = mids[i - 1] if i > 2 else mids[0]
        assert np.linalg.norm(mids[i] - prev) == pytest.approx(abs(p.step_length), abs=1e-12)
        prev_yaw = fs[i - 1].yaw if i > 2 else p.yaw0
        assert fs[i].yaw - prev_yaw == pytest.approx(p.turn_per_step, abs=1e-12)
    # closing step: same mid-path point and heading as the last step
    np.testing.assert_allclose(mids[-1], mids[-2], atol=1e-12)
    assert fs[-1].yaw == pytest.approx(fs[-2].yaw)
    assert fs[-1].yaw == pytest.approx(p.yaw0 + p.n_steps * p.turn_per_step)


def test_ninety_degree_turn_on_a_circular_arc() -> None:
    p = PLANS["turn_left"]
    fs = plan_footsteps(p).footsteps
    assert p.n_steps + 1 <= 12
    assert fs[-1].yaw == pytest.approx(math.pi / 2) and fs[-2].yaw == pytest.approx(math.pi / 2)
    # Chords of length L, heading change δ each: a circle of radius r = L / (2 sin(δ/2)) about (0, r).
    r = p.step_length / (2 * math.sin(p.turn_per_step / 2))
    final_mid = 0.5 * (fs[-1].xy + fs[-2].xy)
    np.testing.assert_allclose(final_mid, [r, r], atol=1e-12)
    left, right = (fs[-1], fs[-2]) if fs[-1].side == "left" else (fs[-2], fs[-1])
    np.testing.assert_allclose(left.xy - right.xy, [-p.step_width, 0.0], atol=1e-12)  # facing +y, left is −x


def _rectangles_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test for two convex polygons (vertices (M, 2))."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        for e in edges:
            n = np.array([-e[1], e[0]])
            pa, pb = a @ n, b @ n
            if pa.max() <= pb.min() or pb.max() <= pa.min():
                return False
    return True


def _corners(f: np.ndarray, length: float, width: float) -> np.ndarray:
    c, s = math.cos(f[3]), math.sin(f[3])
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [0.5 * length, 0.5 * width]
    return local @ np.array([[c, s], [-s, c]]) + f[:2]


def test_feet_never_cross_or_overlap(any_plan: FootstepPlan) -> None:
    p = any_plan.params
    L, R = any_plan.left, any_plan.right
    heading = np.arctan2(np.sin(L[:, 3]) + np.sin(R[:, 3]), np.cos(L[:, 3]) + np.cos(R[:, 3]))
    d = L[:, :2] - R[:, :2]
    lateral = -np.sin(heading) * d[:, 0] + np.cos(heading) * d[:, 1]  # left − right along the path's y
    assert np.all(lateral > p.foot_width)
    for k in range(0, any_plan.n_samples, 5):
        assert not _rectangles_overlap(
            _corners(L[k], p.foot_length, p.foot_width), _corners(R[k], p.foot_length, p.foot_width)
        )


# ---------------------------------------------------------------------------------------------- ZMP reference


def test_zmp_reference_inside_support_polygon(any_plan: FootstepPlan) -> None:
    assert np.all(any_plan.zmp_in_support(any_plan.zmp_ref))
    # independent check with scipy's Delaunay triangulation of the feet in contact
    p = any_plan.params
    for k in range(0, any_plan.n_samples, 7):
        pts = np.vstack([_corners(f, p.foot_length, p.foot_width) for f in any_plan.feet_in_contact(k)])
        assert Delaunay(pts).find_simplex(any_plan.zmp_ref[k], tol=1e-9) >= 0


def test_zmp_reference_pattern(any_plan: FootstepPlan) -> None:
    p, plan = any_plan.params, any_plan
    fs = plan.footsteps
    zmp = plan.zmp_ref
    start_mid = 0.5 * (fs[0].xy + fs[1].xy)
    end_mid = 0.5 * (fs[-1].xy + fs[-2].xy)
    assert np.abs(zmp[plan.t < p.t_start - 1e-9] - start_mid).max(initial=0.0) <= 1e-12
    np.testing.assert_allclose(zmp[-1], end_mid, atol=1e-12)
    end_walk = plan.duration - p.t_end
    assert np.abs(zmp[plan.t >= end_walk + 1e-9] - end_mid).max(initial=0.0) <= 1e-12
    # single support: at the stance sole centre
    for a, b, swing in _swing_runs(plan):
        stance = plan.right if swing == "left" else plan.left
        np.testing.assert_allclose(zmp[a:b], stance[a:b, :2], atol=1e-12)
    # continuous: no jumps, at most the fastest double-support shift per sample
    jump = np.linalg.norm(np.diff(zmp, axis=0), axis=1)
    longest = max(np.linalg.norm(fs[i].xy - fs[j].xy) for i in range(len(fs)) for j in range(len(fs)))
    assert jump.max() <= longest / p.t_double * p.dt + 1e-12
    # linear in double support: the second difference vanishes away from the segment ends
    ds = plan.phase == 0
    inner = ds[1:-1] & ds[:-2] & ds[2:]
    second = np.linalg.norm(zmp[2:] - 2 * zmp[1:-1] + zmp[:-2], axis=1)
    kinks = np.flatnonzero(inner & (second > 1e-12))
    assert len(kinks) <= 2 * (p.n_steps + 3)  # only where a shift starts or ends


def test_support_polygon_matches_scipy_hull(plan: FootstepPlan) -> None:
    p = plan.params
    for k in (0, 400, 500, 1000, plan.n_samples - 1):
        poly = plan.support_polygon(k)
        pts = np.vstack([_corners(f, p.foot_length, p.foot_width) for f in plan.feet_in_contact(k)])
        hull = ConvexHull(pts)
        ref = pts[hull.vertices]  # counter-clockwise in 2-D
        assert len(poly) == len(ref)
        assert {tuple(np.round(v, 12)) for v in poly} == {tuple(np.round(v, 12)) for v in ref}
        area = 0.5 * np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
        assert area == pytest.approx(hull.volume)  # positive: counter-clockwise
    single = plan.support_polygon(int(np.flatnonzero(plan.phase == 1)[10]))
    assert len(single) == 4
    area = 0.5 * np.sum(single[:, 0] * np.roll(single[:, 1], -1) - np.roll(single[:, 0], -1) * single[:, 1])
    assert area == pytest.approx(p.foot_length * p.foot_width)


def test_point_in_convex_polygon_against_delaunay() -> None:
    rng = np.random.default_rng(3)
    hull_pts = rng.normal(size=(12, 2))
    h = ConvexHull(hull_pts)
    poly = hull_pts[h.vertices]
    pts = rng.uniform(-3, 3, size=(4000, 2))
    expected = Delaunay(poly).find_simplex(pts) >= 0
    np.testing.assert_array_equal(points_in_convex_polygon(pts, poly, tol=0.0), expected)
    # vertices and edge midpoints are inside (boundary counts); a point just outside an edge is not
    assert np.all(points_in_convex_polygon(poly, poly))
    mids = 0.5 * (poly + np.roll(poly, -1, axis=0))
    assert np.all(points_in_convex_polygon(mids, poly))
    e = np.roll(poly, -1, axis=0)[0] - poly[0]
    outward = np.array([e[1], -e[0]]) / np.linalg.norm(e)
    assert not points_in_convex_polygon(mids[:1] + 1e-6 * outward, poly)[0]


# ------------------------------------------------------------------------------------------------- swing feet


def test_contact_flags_consistent_with_phase(any_plan: FootstepPlan) -> None:
    plan = any_plan
    c, ph = plan.contact, plan.phase
    assert c.dtype == bool and c.shape == (plan.n_samples, 2)
    assert set(np.unique(ph)) <= {0, 1, 2}
    np.testing.assert_array_equal(c[ph == 0], True)
    assert np.all(c[ph == 1] == [True, False])
    assert np.all(c[ph == 2] == [False, True])
    for foot, vel, col in ((plan.left, plan.left_vel, 0), (plan.right, plan.right_vel, 1)):
        on = c[:, col]
        np.testing.assert_array_equal(foot[on, 2], 0.0)
        np.testing.assert_array_equal(vel[on], 0.0)
    # step_index: 0 before the first lift-off, then 1 … n_steps + 1, never decreasing
    si = plan.step_index
    assert si[0] == 0 and si[-1] == plan.params.n_steps + 1
    assert np.all(np.diff(si) >= 0)
    for a, _b, swing in _swing_runs(plan):
        target = plan.footsteps[si[a] + 1]
        assert target.side == swing


def test_swing_foot_lift_off_landing_and_height(any_plan: FootstepPlan) -> None:
    plan, p = any_plan, any_plan.params
    runs = _swing_runs(plan)
    assert len(runs) == p.n_steps + 1
    vmax = 0.0
    for a, b, side in runs:
        foot, vel = (plan.left, plan.left_vel) if side == "left" else (plan.right, plan.right_vel)
        np.testing.assert_allclose(vel[a], 0.0, atol=1e-12)  # lift-off
        np.testing.assert_allclose(vel[b], 0.0, atol=1e-12)  # landing sample (double support)
        # the velocity goes to zero continuously: last swing sample is O(dt) from landing
        vmax = max(vmax, float(np.abs(vel[a:b]).max()))
        assert np.abs(vel[b - 1]).max() < 0.05 * np.abs(vel[a:b]).max() + 1e-12
        np.testing.assert_allclose(foot[a], foot[a - 1], atol=1e-12)  # leaves from where it stood
        np.testing.assert_allclose(foot[b], foot[b - 1], atol=0.01)
        z = foot[a:b, 2]
        assert z.max() == pytest.approx(p.step_height, rel=1e-3)
        assert np.all(z[1:] > 0.0)
    assert vmax > 0.0


@pytest.mark.parametrize("profile", ["cycloid", "quintic"])
def test_swing_velocities_match_finite_differences(profile: str) -> None:
    p = DEFAULT.replace(swing_profile=profile, n_steps=4, turn_per_step=0.2, dt=0.001)
    plan = plan_footsteps(p)
    for a, b, side in _swing_runs(plan):
        foot, vel = (plan.left, plan.left_vel) if side == "left" else (plan.right, plan.right_vel)
        fd = (foot[a + 2 : b] - foot[a : b - 2]) / (2 * p.dt)
        np.testing.assert_allclose(fd, vel[a + 1 : b - 1], atol=2e-4)
        # the swing lands exactly on its footstep
        target = plan.footsteps[plan.step_index[a] + 1]
        np.testing.assert_allclose(foot[b], [target.x, target.y, 0.0, target.yaw], atol=1e-12)
    # the whole trajectory (including boundaries) is continuous in position
    for foot in (plan.left, plan.right):
        step = np.abs(np.diff(foot, axis=0)).max(axis=0)
        assert step[2] < 1e-3 and step[:2].max() < 2e-3


def test_swing_profiles_closed_form() -> None:
    p = DEFAULT.replace(n_steps=2, dt=0.001)
    for profile in ("cycloid", "quintic"):
        plan = plan_footsteps(p.replace(swing_profile=profile))
        a, b, side = _swing_runs(plan)[1]
        foot = plan.left if side == "left" else plan.right
        tau = (plan.t[a:b] - plan.t[a]) / p.t_single
        if profile == "cycloid":
            s = tau - np.sin(2 * np.pi * tau) / (2 * np.pi)
            z = p.step_height * (1 - np.cos(2 * np.pi * tau)) / 2
        else:
            s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
            z = None
        x0, x1 = foot[a - 1, 0], foot[b, 0]
        np.testing.assert_allclose(foot[a:b, 0], x0 + s * (x1 - x0), atol=1e-12)
        if z is not None:
            np.testing.assert_allclose(foot[a:b, 2], z, atol=1e-12)
        else:  # symmetric bump with its peak at mid-swing
            zz = foot[a:b, 2]
            np.testing.assert_allclose(zz[1:], zz[1:][::-1], atol=1e-9)


# ------------------------------------------------------------------------------------------------ configuration


def test_yaml_holds_the_defaults() -> None:
    assert DEFAULT_GAIT_YAML.is_file()
    assert GaitParams.from_yaml() == GaitParams()
    assert GaitParams.from_yaml(DEFAULT_GAIT_YAML) == GaitParams()
    raw = yaml.safe_load(DEFAULT_GAIT_YAML.read_text())
    assert set(raw) == set(GaitParams().to_dict())


def test_numeric_strings_are_accepted(tmp_path: Path) -> None:
    f = tmp_path / "g.yaml"
    f.write_text("preview_time: 1.6e0\nn_steps: 1.2e1\ncom_height: '0.7'\n")  # YAML 1.1 reads 1.6e0 as a string
    assert isinstance(yaml.safe_load(f.read_text())["preview_time"], str)
    p = GaitParams.from_yaml(f)
    assert (p.preview_time, p.n_steps, p.com_height) == (1.6, 12, 0.7)
    assert isinstance(p.n_steps, int)
    assert GaitParams.from_dict({"dt": np.float64(0.01)}).dt == 0.01


BAD_VALUES = [
    ("t_single", -1, "must be > 0"),
    ("t_double", 0.0, "must be > 0"),
    ("dt", 0, "must be > 0"),
    ("dt", "fast", "must be a number"),
    ("dt", 0.5, "dt must be <="),
    ("com_height", -0.66, "must be > 0"),
    ("preview_time", 0.001, "preview_time must be >= dt"),
    ("n_steps", 0, "must be >= 1"),
    ("n_steps", 2.5, "must be an integer"),
    ("n_steps", "many", "must be a number"),
    ("step_width", 0.05, "foot_width"),
    ("step_height", -0.01, "must be >= 0"),
    ("step_height", True, "bool"),
    ("step_length", float("nan"), "finite"),
    ("turn_per_step", 2.0, "turn_per_step must be within"),
    ("t_start", -0.5, "must be >= 0"),
    ("t_end", [1.0], "must be a number"),
    ("foot_length", None, "must be a number"),
    ("first_swing", "middle", "left"),
    ("first_swing", 1, "first_swing must be one of"),
    ("swing_profile", "linear", "cycloid"),
]


@pytest.mark.parametrize(("field", "value", "message"), BAD_VALUES)
def test_bad_values_raise_naming_the_field(field: str, value: object, message: str) -> None:
    with pytest.raises(GaitConfigError, match=f"gait\\.{field}") as info:
        GaitParams.from_dict({field: value})
    assert message in str(info.value)
    with pytest.raises(GaitConfigError, match=f"gait\\.{field}"):
        DEFAULT.replace(**{field: value})
    with pytest.raises(GaitConfigError, match=f"gait\\.{field}"):
        GaitParams(**{field: value})


def test_error_message_format() -> None:
    with pytest.raises(GaitConfigError, match=r"^gait\.t_single must be > 0, got -1$"):
        GaitParams.from_dict({"t_single": -1})
    assert issubclass(GaitConfigError, ValueError)


def test_unknown_fields_are_named() -> None:
    with pytest.raises(GaitConfigError, match="step_lenght"):
        GaitParams.from_dict({"step_lenght": 0.1})
    with pytest.raises(GaitConfigError, match="bogus"):
        DEFAULT.replace(bogus=1)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("t_single: [0.7\n", "not valid YAML"),
        ("t_single: 0.7\n  dt: : 3\n", "not valid YAML"),
        ("- 1\n- 2\n", "must hold a mapping"),
        ("t_single: -2\n", "gait.t_single"),
        ("gait:\n  t_single: 0.7\n", "unknown field"),
    ],
)
def test_broken_yaml_files(tmp_path: Path, text: str, message: str) -> None:
    f = tmp_path / "gait.yaml"
    f.write_text(text)
    with pytest.raises(GaitConfigError, match=message):
        GaitParams.from_yaml(f)


def test_missing_yaml_file(tmp_path: Path) -> None:
    with pytest.raises(GaitConfigError, match="cannot be read"):
        GaitParams.from_yaml(tmp_path / "nope.yaml")


def test_replace_returns_validated_copy() -> None:
    before = DEFAULT.step_length
    q = DEFAULT.replace(step_length="0.1", first_swing="left")
    assert q.step_length == 0.1 and q.first_swing == "left"
    assert DEFAULT.step_length == before != 0.1  # original unchanged
    assert GaitParams.from_dict(q.to_dict()) == q


def test_plan_arrays_shapes_and_read_only(plan: FootstepPlan) -> None:
    """The plan's arrays have one row per sample and are read-only (numpy's refusal); a point array of the
    wrong length is refused naming both shapes."""
    T = plan.n_samples
    assert plan.t.shape == (T,)
    assert plan.zmp_ref.shape == (T, 2)
    for a in (plan.left, plan.right, plan.left_vel, plan.right_vel):
        assert a.shape == (T, 4)
    assert plan.contact.shape == (T, 2) and plan.phase.shape == (T,) and plan.step_index.shape == (T,)
    with pytest.raises(ValueError, match=r"^assignment destination is read-only$"):
        plan.zmp_ref[0, 0] = 1.0
    with pytest.raises(ValueError, match=rf"^points must have shape \({T}, 2\), got \(3, 2\)$"):
        plan.zmp_in_support(np.zeros((3, 2)))


# The wall-clock time of the 20-step plan + preview (this file's former speed test) is measured by
# benchmarks/bench_gait.py, beside the online generator's; its shapes are checked by
# test_cart_table_trajectory_obeys_the_model on the same default plan.
