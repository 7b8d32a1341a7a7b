"""The online gait generator (rh1_env.gait.online) against independent oracles: forward kinematics,
the batch pipeline on the same footsteps, the cart-table model, the support polygon."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dynamics as dyn
from rh1_env.gait import GaitParams
from rh1_env.gait.footsteps import convex_hull, foot_corners, points_in_convex_polygon
from rh1_env.gait.ik import crouched_configuration
from rh1_env.gait.legik import LegGeometry, legs_com, solve_legs
from rh1_env.gait.online import RING, OnlineGait
from rh1_env.gait.reference import generate_reference

NAMES = ("com", "zmp", "cart_zmp", "feet", "contact", "q", "tau", "mb_zmp")


def play(gen: OnlineGait, samples: int, schedule: dict[int, list] | None = None) -> dict[str, np.ndarray]:
    """Samples 0 … samples−1 of robot 0, with command changes at given samples."""
    out = {k: [] for k in NAMES}
    for k in range(samples):
        if schedule and k in schedule:
            gen.set_command(schedule[k])
        for n in NAMES:
            out[n].append(gen.sample(n, k)[0].copy())
        gen.advance(1)
    return {k: np.array(v) for k, v in out.items()}


@pytest.fixture(scope="module")
def model():
    return dyn.rh1_model()


def test_closed_form_leg_ik_inverts_forward_kinematics(model) -> None:
    geo = LegGeometry.from_model(model)
    data = model.create_data()
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = crouched_configuration(model, bend=rng.uniform(0.2, 0.8))
        q[:3] = rng.normal(size=3) * 0.3
        q[3:7] = Rotation.from_rotvec(rng.normal(size=3) * 0.3).as_quat()
        idx = 7 + geo.joints.ravel()
        q[idx] += rng.uniform(-0.2, 0.2, 12)
        q[7 + geo.joints[:, 3]] = np.abs(q[7 + geo.joints[:, 3]]) + 0.05  # knees bent
        dyn.forward_kinematics(model, data, q)
        soles = np.stack([data.oMf[model.frame_id("l_sole")], data.oMf[model.frame_id("r_sole")]])
        legs, ok = solve_legs(geo, data.oMi[0, :3, 3], data.oMi[0, :3, :3], soles)
        assert ok
        np.testing.assert_allclose(legs, q[idx], atol=1e-10)
        # the cheap COG equals the whole-body COG with the arms and waist at zero
        q2 = q.copy()
        q2[7:] = 0.0
        q2[idx] = legs
        com = np.zeros(3)
        legs_com(geo.packed(), data.oMi[0, :3, 3].copy(), data.oMi[0, :3, :3].copy(), legs, com, np.zeros((3, 3, 3)))
        np.testing.assert_allclose(com, dyn.center_of_mass(model, data, q2), atol=1e-12)


def test_leg_geometry_rejects_another_structure(model) -> None:
    from dataclasses import replace

    bk = model.body_kin.copy()
    bk[model.joint_id("l_knee_pitch") + 1, 12 + 3 : 12 + 6] = [1.0, 0.0, 0.0]  # knee about x
    with pytest.raises(ValueError, match="l_knee_pitch"):
        LegGeometry.from_model(replace(model, body_kin=bk))


def test_constant_command_reproduces_the_batch_generator(model) -> None:
    """Same footsteps as generate_reference (first stage), COG and ZMP within 1 mm after the start."""
    p = GaitParams.from_yaml()
    vx = p.step_length / p.step_period
    gen = OnlineGait(1, p, model, start_delay=0.8)
    gen.reset(0, command=[vx, 0.0, 0.0])
    ref = generate_reference(p.replace(n_steps=20, t_start=0.8), model, multibody_passes=0)
    # compare while the batch plan is not yet closing (its preview would see the closing step)
    K = int((ref.params.duration - p.t_end - p.preview_time - 2 * p.step_period) / p.dt)
    out = play(gen, K)
    after = int(2.5 / p.dt)
    assert np.abs(out["com"][after:, :2] - ref.com[after:K, :2]).max() < 1e-6
    assert np.abs(out["com"][:, :2] - ref.com[:K, :2]).max() < 1e-3
    assert np.abs(out["zmp"] - ref.zmp[:K]).max() < 1e-9
    np.testing.assert_allclose(out["feet"][:, 0], ref.left[:K], atol=1e-9)
    np.testing.assert_allclose(out["feet"][:, 1], ref.right[:K], atol=1e-9)
    np.testing.assert_array_equal(out["contact"] > 0.5, ref.contact[:K])
    legs = 7 + LegGeometry.from_model(model).joints.ravel()
    assert np.abs(out["q"][after:, legs] - ref.q[after:K, legs]).max() < 1e-3
    # the joint references realise the COG and the soles (forward kinematics)
    data = model.create_data()
    for k in range(0, K, 97):
        q = out["q"][k]
        np.testing.assert_allclose(dyn.center_of_mass(model, data, q), out["com"][k], atol=1e-5)
        dyn.forward_kinematics(model, data, q)
        for s, frame in enumerate(("l_sole", "r_sole")):
            np.testing.assert_allclose(data.oMf[model.frame_id(frame), :3, 3], out["feet"][k, s, :3], atol=1e-9)


def test_feedforward_is_the_contact_consistent_inverse_dynamics(model) -> None:
    """Away from contact switches (where it is interpolated over 20 ms) the torques are
    feedforward.py's on the same reference."""
    from rh1_env.gait.feedforward import contact_consistent_feedforward

    p = GaitParams.from_yaml()
    gen = OnlineGait(1, p, model, start_delay=0.8)
    gen.reset(0, command=[p.step_length / p.step_period, 0.0, 0.0])
    ref = generate_reference(p.replace(n_steps=6, t_start=0.8), model, multibody_passes=0)
    K = 1200
    out = play(gen, K)
    ff = contact_consistent_feedforward(model, ref)[:K]
    switch = np.flatnonzero(np.any(np.diff(ref.contact[:K], axis=0), axis=1))
    far = np.ones(K, dtype=bool)
    far[:20] = False
    far[-3:] = False  # configuration_rates is one-sided at the end of the samples
    for s in switch:
        far[max(s - 6, 0) : s + 7] = False
    err = np.abs(out["tau"][far] - ff[far]).max()
    assert err < 0.5, err  # N·m, of torques up to ~60 N·m
    # the reference motion's own ZMP: reference.multibody_zmp (RNEA in Python) on the online samples
    from rh1_env.gait.reference import configuration_rates, multibody_zmp

    v, a = configuration_rates(model, out["q"], p.dt)
    mb = multibody_zmp(model, out["q"], v, a)
    assert np.abs(out["mb_zmp"][far] - mb[far]).max() < 2e-3
    assert 0.005 < np.sqrt(np.mean(np.sum((mb[far] - out["zmp"][far]) ** 2, axis=1))) < 0.05  # ≈ 2 cm off the plan


FWD, BACK, LEFT, RIGHT = (0.19, 0.0, 0.0), (-0.1, 0.0, 0.0), (0.0, 0.1, 0.0), (0.0, -0.1, 0.0)
TURN, FWD_TURN, FAST, STOP = (0.1, 0.0, 0.3), (0.19, 0.0, 0.3), (0.25, -0.05, -0.2), (0.0, 0.0, 0.0)
STEADY = {"FWD": FWD, "BACK": BACK, "LEFT": LEFT, "RIGHT": RIGHT, "TURN": TURN, "FWD_TURN": FWD_TURN, "FAST": FAST}
COMMANDS = {**STEADY, "STOP": STOP}
SCHEDULE = {0: FWD, 700: FWD_TURN, 1400: LEFT, 2100: STOP, 3000: FAST, 3700: BACK, 4400: STOP}
ROUGH = ("com", "q", "sole", "sole_yaw", "sole_switch", "sole_yaw_switch", "tau")


def walk(gen: OnlineGait, samples: int, changes: tuple[tuple[int, tuple], ...] = ()) -> dict[str, np.ndarray]:
    """Samples 0 … samples−1 of robot 0 of a generator just reset, each command of ``changes`` (sample,
    command) acting from its sample on (set when the frontier reaches it). Read in blocks through ``sample``
    (robot 0 repeated), each sample once the consumer's present (frontier − lead) has reached it, as ``play``
    reads them."""
    names = ("com", "q", "feet", "contact", "tau")
    out: dict[str, list] = {n: [] for n in names}
    todo = sorted(changes)
    read = 0
    while read < samples:
        if todo and int(gen.frontier[0]) == todo[0][0]:
            gen.set_command(todo.pop(0)[1])
        stop = read + RING // 2 + gen.lead  # stay within the ring
        stop = min(stop, samples - 1 + gen.lead, todo[0][0] if todo else stop)
        gen.advance(stop - int(gen.frontier[0]))
        ks = np.arange(read, min(int(gen.frontier[0]) - gen.lead + 1, samples))
        for n in names:
            out[n].append(gen.sample(n, ks, np.zeros(len(ks), dtype=np.int64)).copy())
        read += len(ks)
    return {n: np.concatenate(v) for n, v in out.items()}


def roughness(out: dict[str, np.ndarray], a: int, b: int) -> dict[str, float]:
    """The largest sample-to-sample departures over samples a … b−1: a jump is a departure from the previous
    samples' straight-line continuation, so the COG (x, y), the joint angles and the sole poses are measured
    by their second differences (a smooth motion's is ~acceleration · dt²: COG ≤ 5e-5 m, joints ≤ 1.1e-3 rad;
    the joints' first difference, up to 0.018 rad of ordinary joint speed, would hide a jump of that size);
    the soles also by their first difference at the samples where a contact switches (lift-off, touch-down:
    the swing profiles start and land with zero speed); the feed-forward torque by its first difference
    (it has no smoothness of a higher order: the contact wrench is split linearly over a double support)."""
    com, q, feet, on, tau = (out[n][a:b] for n in ("com", "q", "feet", "contact", "tau"))
    switch = np.flatnonzero(np.any(np.diff(on, axis=0) != 0, axis=1))
    step = np.abs(np.diff(feet, axis=0))[switch]
    return {
        "com": float(np.abs(np.diff(com[:, :2], 2, axis=0)).max()),
        "q": float(np.abs(np.diff(q[:, 7:], 2, axis=0)).max()),
        "sole": float(np.abs(np.diff(feet[..., :3], 2, axis=0)).max()),
        "sole_yaw": float(np.abs(np.diff(feet[..., 3], 2, axis=0)).max()),
        "sole_switch": float(step[..., :3].max(initial=0.0)),
        "sole_yaw_switch": float(step[..., 3].max(initial=0.0)),
        "tau": float(np.abs(np.diff(tau, axis=0)).max()),
    }


@pytest.fixture(scope="module")
def steady(model) -> dict[str, dict[str, float]]:
    """``roughness`` of steady walking under each constant command of STEADY (from 2.5 s, when the start has
    settled, for 4.5 s: five steps, both feet's lift-offs and touch-downs at each phase of the feed-forward's
    stride), and standing (zero)."""
    out = {}
    for name, command in STEADY.items():
        gen = OnlineGait(1, GaitParams.from_yaml(), model, start_delay=0.8)
        gen.reset(0, command=command)
        out[name] = roughness(walk(gen, 1400), 500, 1400)
    out["STOP"] = dict.fromkeys(ROUGH, 0.0)
    return out


# How far a command change may exceed steady walking under the commands before and after it. Stopping gets more:
# while the command slews to zero the next planned step shrinks with it (L = vx T → 0), and at the sample it reaches
# zero the plan switches to the half step (half the last committed step, module doc item 1): the planned
# footstep jumps by up to 8 cm with no command change at that sample, and the preview answers it. Measured over
# all change times within a step (every 5 ms, from 0.19, 0.25 and 0.3 m/s): COG 2.07×, feed-forward 2.58× the
# steady figure; the other quantities and every other change stay within 1.35× (stop → walk: torque 1.84×).
FACTOR = 2.0
STOP_FACTOR = {"com": 3.0, "tau": 3.0}


def assert_within_steady(rough: dict[str, float], steady: dict[str, dict[str, float]], before: str, after: str) -> None:
    """Every ``roughness`` figure of a change before → after within FACTOR (STOP_FACTOR when stopping) of the
    larger of the two commands' steady walking (exact zeros stay zero: a walk without a turn keeps yaw 0)."""
    for name in ROUGH:
        factor = STOP_FACTOR.get(name, FACTOR) if after == "STOP" else FACTOR
        bound = factor * max(steady[before][name], steady[after][name])
        assert rough[name] <= bound + 1e-12, f"{before} → {after}: {name} {rough[name]:.3g} > {bound:.3g}"


@pytest.fixture(scope="module")
def scheduled(model):
    gen = OnlineGait(1, GaitParams.from_yaml(), model, start_delay=0.8)
    gen.reset(0)
    return play(gen, 5400, SCHEDULE), gen


def test_command_changes_are_continuous_and_inside_the_support_polygon(scheduled, steady) -> None:
    """Along SCHEDULE (from standing: turning, side-stepping, stopping, fast, backwards, stopping) the COG,
    joints, soles and feed-forward stay within FACTOR of the steady walking of the commands involved (oracle: the
    generator's own steady walking, ``steady``), and the cart-table ZMP inside the support polygon."""
    out, _ = scheduled
    names = {v: k for k, v in COMMANDS.items()}
    ks = sorted(SCHEDULE)
    for j, (k0, k1) in enumerate(zip(ks, [*ks[1:], len(out["com"])], strict=True)):
        before = "STOP" if j == 0 else names[SCHEDULE[ks[j - 1]]]
        assert_within_steady(roughness(out, max(k0 - 2, 0), k1), steady, before, names[SCHEDULE[k0]])
    assert np.abs(np.diff(out["com"][:, :2], axis=0)).max() < 1.0 * 0.005  # no step faster than 1 m/s
    p = GaitParams.from_yaml()
    for k in range(len(out["com"])):
        on = out["contact"][k] > 0.5
        poly = convex_hull(
            np.vstack(
                [
                    foot_corners(f[0], f[1], f[3], p.foot_length, p.foot_width)
                    for f, o in zip(out["feet"][k], on, strict=True)
                    if o
                ]
            )
        )
        assert points_in_convex_polygon(out["cart_zmp"][k][None], poly, 1e-9)[0], k


CHAIN = ("FWD", "TURN", "FWD", "BACK", "LEFT", "RIGHT", "STOP", "FWD", "FAST", "STOP", "LEFT")


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_sudden_command_changes_at_random_times_stay_as_smooth_as_steady_walking(model, steady, seed) -> None:
    """Sudden changes along CHAIN (forward → turn → forward → back → side steps left → right → stop → walk from
    standing → fast → stop → side steps), each after two steps plus a random time within a step (so at a random
    phase; a stop gets 4.5 s to come to standing): over each change's samples the COG, joint, sole-pose and
    feed-forward figures of ``roughness`` stay within FACTOR (stopping: STOP_FACTOR) of the steady walking of the
    commands before and after it (oracle: the generator's own steady walking, ``steady``, same code path)."""
    rng = np.random.default_rng(seed)
    p = GaitParams.from_yaml()
    step = round((p.t_single + p.t_double) / p.dt)  # 170 samples
    ks, k = [], 3 * step + int(rng.integers(step))
    for after in CHAIN[1:]:
        ks.append(k)
        k += (900 if after == "STOP" else 2 * step) + int(rng.integers(step))
    gen = OnlineGait(1, p, model, start_delay=0.8)
    gen.reset(0, command=COMMANDS[CHAIN[0]])
    out = walk(gen, k, tuple((kk, COMMANDS[c]) for kk, c in zip(ks, CHAIN[1:], strict=True)))
    for j, (k0, k1) in enumerate(zip(ks, [*ks[1:], k], strict=True)):
        assert_within_steady(roughness(out, k0 - 2, k1), steady, CHAIN[j], CHAIN[j + 1])


def test_zero_command_stands_with_the_feet_together_then_walks_again(scheduled) -> None:
    out, _ = scheduled
    p = GaitParams.from_yaml()
    k = 2990  # 4.45 s after the stop command (from side-stepping at 0.1 m/s: two half steps, then closing)
    feet = out["feet"][k]
    assert np.all(out["contact"][k] > 0.5)
    assert abs(np.linalg.norm(feet[0, :2] - feet[1, :2]) - p.step_width) < 1e-9 and abs(feet[0, 3] - feet[1, 3]) < 1e-12
    mid = 0.5 * (feet[0, :2] + feet[1, :2])
    np.testing.assert_allclose(out["zmp"][k], mid, atol=1e-12)
    assert np.linalg.norm(out["com"][k, :2] - mid) < 2e-3
    assert np.all(out["contact"][2900:3000] > 0.5)  # standing
    assert np.any(out["contact"][3000:3800] < 0.5)  # and walking again
    assert np.linalg.norm(out["com"][3600, :2] - out["com"][3000, :2]) > 0.1


def test_committed_footsteps_do_not_move(model) -> None:
    p = GaitParams.from_yaml()
    gen = OnlineGait(1, p, model, start_delay=0.8)
    gen.reset(0, command=[0.19, 0.0, 0.0])
    out = play(gen, 260)  # lift-off of the first step at 0.95 s = sample 190; mid-swing now
    swing = int(np.flatnonzero(out["contact"][-1] < 0.5)[0])
    target = gen.ph[0, 12:15].copy()
    gen.set_command([0.0, 0.1, 0.4])
    out2 = play_more(gen, 260, 400)
    landed = out2["feet"][-1, swing]
    np.testing.assert_allclose(landed[[0, 1, 3]], target, atol=1e-12)


def play_more(gen: OnlineGait, k0: int, k1: int) -> dict[str, np.ndarray]:
    out = {k: [] for k in NAMES}
    for k in range(k0, k1):
        for n in NAMES:
            out[n].append(gen.sample(n, k)[0].copy())
        gen.advance(1)
    return {k: np.array(v) for k, v in out.items()}


@pytest.mark.parametrize(
    ("command", "match"),
    [
        ([np.nan, 0.0, 0.0], "NaN"),
        ([0.1, 0.0], "shape"),
        ([0.5, 0.0, 0.0], "vx = 0.5 m/s is out of range"),
        ([0.0, 0.3, 0.0], "vy = 0.3 m/s is out of range"),
        ([0.0, 0.0, 0.9], "wz = 0.9 rad/s is out of range"),
        ([0.3, 0.0, 0.4], "outer foot"),
    ],
)
def test_bad_commands_raise_naming_them(model, command, match) -> None:
    gen = OnlineGait(2, GaitParams.from_yaml(), model)
    with pytest.raises(ValueError, match=match):
        gen.set_command(command)


def test_a_closing_step_ends_in_standing_even_if_a_command_comes_during_it(model) -> None:
    """A closing step is committed at lift-off: the ZMP then returns to mid-feet (the plan within the step
    does not flip, which would jerk the COG), and a command given meanwhile starts a new walk afterwards."""
    p = GaitParams.from_yaml()
    gen = OnlineGait(1, p, model, start_delay=0.8)
    gen.reset(0, command=[0.19, 0.0, 0.0])
    play(gen, 600)
    gen.set_command([0.0, 0.0, 0.0])
    k = 600
    while not (gen.ph[0, 0] == 3 and gen.ph[0, 4] > 0.5):  # until a closing swing has begun
        play_more(gen, k, k + 1)
        k += 1
    gen.set_command([0.15, 0.0, 0.0])
    out = play_more(gen, k, k + 1200)
    swing = int(np.flatnonzero(np.any(out["contact"] < 0.5, axis=1))[0])  # the closing swing (the rings lag)
    land = swing + int(np.flatnonzero(np.all(out["contact"][swing:] > 0.5, axis=1))[0])
    stand = land + round(p.t_double / p.dt) + 1
    mid = 0.5 * (out["feet"][stand, 0, :2] + out["feet"][stand, 1, :2])
    np.testing.assert_allclose(out["zmp"][stand], mid, atol=1e-12)
    assert np.all(out["contact"][land : stand + round(0.8 / p.dt) - 10] > 0.5)  # stands until the start delay
    assert np.any(out["contact"][stand:] < 0.5)  # then walks again


def _outside_support(gen: OnlineGait, k: int) -> np.ndarray:
    """(N,) how far (m) each robot's cart-table ZMP at sample k lies outside the hull of the soles in
    contact (≤ 0: inside; a lower bound on the distance when outside a single sole), from the rings."""
    cz, feet, on = gen.sample("cart_zmp", k), gen.sample("feet", k), gen.sample("contact", k) > 0.5
    out = np.zeros(gen.num)
    single = on.sum(1) == 1
    f = feet[np.arange(gen.num), np.argmax(on, 1)]  # the one sole in contact (single support)
    d = cz - f[:, :2]
    c, s_ = np.cos(f[:, 3]), np.sin(f[:, 3])
    local = np.abs(np.stack([c * d[:, 0] + s_ * d[:, 1], -s_ * d[:, 0] + c * d[:, 1]], 1)) - [0.11, 0.065]
    out[single] = local[single].max(1)
    for i in np.flatnonzero(~single):
        soles = [foot_corners(g[0], g[1], g[3], 0.22, 0.13) for g, o in zip(feet[i], on[i], strict=True) if o]
        poly = convex_hull(np.vstack(soles))
        edge = np.roll(poly, -1, 0) - poly
        rel = cz[i] - poly
        out[i] = -((edge[:, 0] * rel[:, 1] - edge[:, 1] * rel[:, 0]) / np.linalg.norm(edge, axis=1)).min()
    return out


def test_cart_table_zmp_stays_in_the_support_polygon_under_random_commands(model) -> None:
    """Commands drawn at the env's pace (every U(4, 10) s, 10 % zero, from the default ranges) for 32 robots
    × 60 s: the cart-table ZMP of the reference COG never leaves the support polygon. (Committing steps
    at their lift-off put it out in 20 of these 383 360 samples, up to 6.5 cm: after a command late in
    a double support.)"""
    p = GaitParams.from_yaml()
    N = 32
    gen = OnlineGait(N, p, model)
    rng = np.random.default_rng(0)
    for i in range(N):
        gen.reset(i)
    lo = np.array([-0.1, -0.1, -0.4])
    hi = np.array([0.3, 0.1, 0.4])

    def draw() -> np.ndarray:
        if rng.uniform() < 0.1:
            return np.zeros(3)
        while True:
            c = rng.uniform(lo, hi)
            try:
                gen.check_reach(c)
                return c
            except ValueError:
                continue

    nxt = np.zeros(N)
    worst = -np.inf
    for k in range(12000):
        t = k * p.dt
        for i in np.flatnonzero(t >= nxt):
            gen.set_command(draw(), [i])
            nxt[i] = t + rng.uniform(4.0, 10.0)
        gen.advance(1)
        if k >= 20:
            worst = max(worst, _outside_support(gen, k).max())
    assert worst <= 1e-9, f"cart-table ZMP {worst * 100:.2f} cm outside the support polygon"


def test_a_step_is_committed_when_the_foot_before_it_lands(model) -> None:
    """A command given in the double support before a lift-off does not move that step: it acts from the
    step after it."""
    p = GaitParams.from_yaml()
    gen = OnlineGait(1, p, model, start_delay=0.8)
    gen.reset(0, command=[0.19, 0.0, 0.0])
    k = 0
    while not (gen.ph[0, 0] == 2 and gen.ph[0, 3] >= 0 and k > 400):  # a double support in mid-walk
        gen.advance(1)
        k += 1
    gen.advance(5)
    committed = gen.ph[0, 22:25].copy()
    swing = int(gen.ph[0, 3])
    gen.set_command([0.0, 0.1, 0.4])
    while gen.ph[0, 0] != 3:  # its lift-off
        gen.advance(1)
    np.testing.assert_array_equal(gen.ph[0, 12:15], committed)
    while gen.ph[0, 0] == 3:  # it lands where it was committed
        gen.advance(1)
    np.testing.assert_allclose(gen.ph[0, 6 + 3 * swing : 9 + 3 * swing], committed, atol=0)


def test_fast_forward_gives_the_samples_of_making_every_one(model) -> None:
    """``fast_forward`` (reference state initialisation) leaves out joints and torques except at its end:
    every sample the environment reads afterwards (frontier − 9 onward) equals that of ``advance``."""
    gens = [OnlineGait(1, GaitParams.from_yaml(), model) for _ in range(2)]
    for g in gens:
        g.reset(0, command=[0.2, 0.05, 0.2])
    gens[0].advance(800)
    gens[1].fast_forward(0, 800)
    front = int(gens[0].frontier[0])
    assert front == int(gens[1].frontier[0])
    for name in ("q", "tau", "com", "com_vel", "zmp", "cart_zmp", "feet", "contact", "mb_zmp", "steps"):
        for k in range(front - 9, front - 4):
            np.testing.assert_array_equal(gens[0].sample(name, k), gens[1].sample(name, k), err_msg=f"{name}[{k}]")


def test_a_step_offset_moves_the_step_about_to_swing_and_every_later_one(model) -> None:
    """Capture-point stepping: an offset set in a double support moves that step's target by it at its
    lift-off, and every later footstep and, once the preview settles, the COG by the same translation
    (the planner is translation-invariant; the oracle is the same walk without the offset)."""
    p = GaitParams.from_yaml()
    gen = OnlineGait(2, p, model, start_delay=0.8)
    for i in range(2):
        gen.reset(i, command=[0.1, 0.0, 0.0])
    k = 0
    while not (gen.ph[0, 0] == 2 and gen.ph[0, 3] >= 0 and k > 400):  # a double support in mid-walk
        gen.advance(1)
        k += 1
    swing = int(gen.ph[0, 3])
    off = np.array([0.03, 0.04 if swing == 0 else -0.04])  # ahead and out to the swing foot's side
    gen.set_step_offset(off, [1])
    while gen.ph[0, 0] != 3:
        gen.advance(1)
    np.testing.assert_allclose(gen.ph[1, 12:14] - gen.ph[0, 12:14], off, atol=1e-12)
    assert gen.ph[1, 14] == gen.ph[0, 14]
    assert not gen.ph[:, 27:29].any()  # used up
    for _ in range(3):  # the next three landings
        while gen.ph[0, 0] == 3:
            gen.advance(1)
        while gen.ph[0, 0] != 3:
            gen.advance(1)
        np.testing.assert_allclose(gen.ph[1, 12:14] - gen.ph[0, 12:14], off, atol=1e-12)
    gen.advance(400)
    k = int(gen.frontier[0]) - 1
    com = gen.sample("com", k)
    np.testing.assert_allclose(com[1, :2] - com[0, :2], off, atol=1e-3)


def test_a_large_step_offset_is_cut_to_the_step_limits(model) -> None:
    p = GaitParams.from_yaml()
    gen = OnlineGait(1, p, model, start_delay=0.8)
    gen.reset(0, command=[0.19, 0.0, 0.0])
    lmax, smax = p.max_step_length, p.max_side_step
    for _ in range(6):  # six steps, each given a 1 m offset forward and out
        while gen.ph[0, 0] != 2:
            gen.advance(1)
        swing = int(gen.ph[0, 3])
        gen.set_step_offset([1.0, 1.0 if swing == 0 else -1.0])
        stance = gen.ph[0, 6 + 3 * (1 - swing) : 9 + 3 * (1 - swing)].copy()
        while gen.ph[0, 0] != 3:
            gen.advance(1)
        d = gen.ph[0, 12:14] - stance[:2]  # swing target from the stance sole (heading 0)
        advance, side = abs(d[0]), abs(d[1]) - p.step_width
        assert (advance / lmax) ** 2 + (side / smax) ** 2 <= 1.0 + 1e-9
        assert side >= -1e-9
    gen.advance(200)  # the IK reaches every sole (an out-of-reach sole raises)
    with pytest.raises(ValueError, match="offset must be finite"):
        gen.set_step_offset([np.nan, 0.0])
