"""Every observation slot of Rh1Walk-v1 and Rh1Walk-v0 against its documented definition (the tables in
``rh1_env/command_env.py`` and ``rh1_env/walk_env.py``, ``OBS_LAYOUT_V1`` / ``OBS_LAYOUT``).

Each slot is recomputed here in numpy from quantities found independently of the observation kernels: the
simulator's public q, v and per-point contact forces (``BatchSimulator.contact_force``); Pinocchio on the same
URDF for the COG, the sole frames and the contact points' positions (``tests/pin_helpers.py``); scipy's
rotations of q's quaternion (x, y, z, w, ``docs/dynamics.md``); the online gait's public rings
(``OnlineGait.sample``) and, for v0, the episode's ``ReferenceGait``. Slots are indexed through
``observation_structure`` so that a reordering of the layout does not break the tests. The float64 observations
of the batched core (``core.evaluate``) are compared at 1e-9 relative; the single env's float32 observation is
compared once at float32 rounding.

The stance sole is checked as documented: the reference's support foot, found from the reference's contact
schedule (in double support the foot that carries the next single support; with no single support planned, the
left), and the sole's pose is Pinocchio's. The reference COG and ZMP slots are in that stance-sole frame (the
documented definition), not in the pelvis frame.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dynamics as dyn
from rh1_env.command_env import Rh1WalkV1Env, Rh1WalkV1VectorEnv
from rh1_env.vector_env import Rh1WalkVectorEnv

from .pin_helpers import ContactKinematics, PinPair, RobotWorld, pin

REL = 1e-9  # relative tolerance where the oracle is the same formula in float64
ABS = 1e-10  # absolute floor (m, rad, m/s): float64 rounding of O(1) quantities
AHEAD_S = (0.1, 0.2, 0.4)  # s: the documented look-ahead of the reference ZMP (and, v0, COG)


# ---------------------------------------------------------------------------------------------------------------
# oracles


def wrap(x: np.ndarray | float) -> np.ndarray:
    """Angles wrapped to (−π, π]."""
    return np.pi - np.mod(np.pi - np.asarray(x, dtype=float), 2.0 * np.pi)


def in_frame(p: np.ndarray, origin: np.ndarray, yaw: float) -> np.ndarray:
    """Point(s) p (…, 2) in the planar frame at ``origin`` with heading ``yaw``: Rz(yaw)ᵀ (p − origin)."""
    d = np.asarray(p, dtype=float)[..., :2] - origin
    d3 = np.concatenate([d.reshape(-1, 2), np.zeros((d.reshape(-1, 2).shape[0], 1))], axis=1)
    return Rotation.from_euler("z", yaw).inv().apply(d3)[:, :2].reshape(d.shape)


def along(v: np.ndarray, yaw: float) -> np.ndarray:
    """A planar vector v (2,) in axes turned by ``yaw``: Rz(yaw)ᵀ v."""
    return Rotation.from_euler("z", yaw).inv().apply([v[0], v[1], 0.0])[:2]


World = RobotWorld


class Kinematics(ContactKinematics):
    """The shared Pinocchio oracle (``tests/pin_helpers.py``) and the body slots by their definitions."""

    def body_slots(self, q: np.ndarray, v: np.ndarray, forces: np.ndarray, stance: int) -> tuple[dict, World]:
        """The documented body slots (joint_pos … foot_force) of a robot at (q, v) with the given stance foot."""
        w = self.world(q, forces)
        R = Rotation.from_quat(q[3:7])  # scipy's order is (x, y, z, w), the simulator's
        origin, yaw = w.sole_xy[stance], w.sole_yaw[stance]
        return (
            {
                "joint_pos": q[7:],
                "joint_vel": v[6:],
                "gravity": R.inv().apply([0.0, 0.0, -1.0]),
                "base_lin_vel": v[0:3],  # the free-flyer twist, body frame (checked by finite differences below)
                "base_ang_vel": v[3:6],
                "base_height": np.array([q[2] - self.floor]),
                "com": np.append(in_frame(w.com[:2], origin, yaw), w.com[2] - self.floor),
                "zmp": np.zeros(2) if w.zmp is None else in_frame(w.zmp, origin, yaw),
                "foot_force": w.foot_fz / self.mg,
            },
            w,
        )


def check_slots(
    obs: np.ndarray,
    structure: dict[str, slice],
    want: dict,
    errs: dict,
    rel: float = REL,
    atol: float = ABS,
    where: str = "",
) -> None:
    """Each named slot of ``obs`` against ``want`` within atol + rel·max|want|; the worst errors go into errs."""
    for name, w in want.items():
        got = obs[structure[name]]
        w = np.asarray(w, dtype=float).ravel()
        assert got.shape == w.shape, (name, got.shape, w.shape)
        err = float(np.max(np.abs(got - w)))
        errs[name] = max(errs.get(name, 0.0), err)
        tol = atol + rel * float(np.max(np.abs(w)))
        assert err <= tol, f"{where} {name}: |obs − definition| = {err:.3g} > {tol:.3g}\nobs {got}\ndef {w}"


def report(title: str, errs: dict) -> None:
    print(f"\n{title}: worst |obs − definition| per slot")
    for k, e in errs.items():
        print(f"  {k:16s} {e:.2e}")


# ---------------------------------------------------------------------------------------------------------------
# the scripted walk on Rh1Walk-v1, recorded with the reference's rings


@dataclass
class V1Walk:
    env: Rh1WalkV1VectorEnv
    kin: Kinematics
    steps: list = field(default_factory=list)  # per control step: dict
    hist: dict = field(default_factory=dict)  # ring name -> (N, samples, ...) every sample made so far
    commands: list = field(default_factory=list)  # per control step: (N, 3) the command set by the test
    stop_sample: int = 0  # robot 0's command goes to zero at this sample
    settle: int = 0  # the planner's command (rate-limited from 0 at reset) has reached the command by this sample
    stride_samples: int = 0


COMMANDS_V1 = np.array([[0.2, 0.0, 0.3], [0.1, 0.05, -0.25]])  # robot 0 turns left (first swing left)
STOP_STEP = 120  # control step at which robot 0 is told to stop
WALK_STEPS = 330  # control steps checked
TAIL_STEPS = 52  # further steps that only record the reference's schedule (what comes after the last checked)
HIST_NAMES = ("contact", "feet", "zmp", "com")


@pytest.fixture(scope="module")
def walk_v1(rh1_pin: PinPair) -> V1Walk:
    from agents.scripted import ScriptedPolicy

    env = Rh1WalkV1VectorEnv(2, parallel=False)
    core = env.core
    env.reset(seed=[7, 8], options={"command": COMMANDS_V1})
    kin = Kinematics(rh1_pin, core.sim)
    policy = ScriptedPolicy(env)
    p = core.params
    rec = V1Walk(env, kin, stride_samples=round((p.t_single + p.t_double) / p.dt))
    # the planner follows the command through a rate limit of 1 m/s², 1 m/s², 2 rad/s² (OnlineGait module doc)
    rec.settle = math.ceil(np.max(np.abs(COMMANDS_V1) / [1.0, 1.0, 2.0]) / p.dt) + 1
    total = (WALK_STEPS + TAIL_STEPS) * core.chunks + core.gen.lead + 1
    rec.hist = {n: np.full((2, total, *core.gen.rings[n].shape[2:]), np.nan) for n in HIST_NAMES}
    command = COMMANDS_V1.copy()
    obs = core.evaluate()[0]
    for t in range(WALK_STEPS + TAIL_STEPS + 1):
        k = core.sample_index().copy()
        assert np.all(k == t * core.chunks), "the robots' sample: one control period = chunks samples"
        gen = core.gen
        row = {
            "obs": obs.copy(),
            "k": k,
            "q": core.sim.q.copy(),
            "v": core.sim.v.copy(),
            "state": core.sim.states.copy(),
            "forces": core.sim.contact_force.copy(),
            "command": command.copy(),
            "ring": {
                n: gen.sample(n, k).copy()
                for n in ("com", "com_vel", "zmp", "zmp_ahead", "steps", "stride", "mb_zmp", "q", "stance")
            },
            "q_near": np.stack([gen.sample("q", np.maximum(k + d, 0)) for d in (-2, -1, 0, 1, 2)]),
            "com_near": np.stack([gen.sample("com", np.maximum(k + d, 0)) for d in (-2, -1, 0, 1, 2)]),
        }
        if t <= WALK_STEPS:
            rec.steps.append(row)
        for kk in range(int(k[0]), int(gen.frontier[0])):  # every sample made (the ring keeps the last 64)
            for n in HIST_NAMES:
                rec.hist[n][:, kk] = gen.sample(n, kk)
        if t == WALK_STEPS + TAIL_STEPS:
            break
        if t == STOP_STEP:
            command[0] = 0.0
            env.set_command(command[0], robots=[0])
            rec.stop_sample = int(gen.frontier[0])  # a command acts from the frontier on
        diverged = core.apply(policy(obs))
        obs, _, terminated, _, _ = core.evaluate(diverged)
        assert not terminated.any(), f"the scripted walk fell at step {t}"
    return rec


def stance_from_schedule(contact: np.ndarray, k: int) -> int:
    """The documented stance foot at sample k from the reference's contact schedule (samples, 2): in single
    support the foot on the floor; in double support the support foot of the next single support; none
    planned (standing: both feet down for a whole step period and more), the left."""
    for kk in range(k, contact.shape[0]):
        c = contact[kk]
        if np.isnan(c).any():
            assert kk - k > 200, "the recorded schedule must reach a step period (170 samples) beyond k"
            break
        if c[0] != c[1]:
            return 0 if c[0] > 0.5 else 1
    return 0


def landings(contact: np.ndarray, feet: np.ndarray) -> list[tuple[int, np.ndarray]]:
    """(sample, (x, y, yaw)) of every landing in the schedule: a foot's contact going from 0 to 1."""
    out = []
    for kk in range(1, contact.shape[0]):
        if np.isnan(contact[kk]).any():
            break
        for f in range(2):
            if contact[kk - 1, f] < 0.5 <= contact[kk, f]:
                out.append((kk, feet[kk, f, [0, 1, 3]].copy()))
    return out


def liftoffs(contact: np.ndarray) -> list[int]:
    return [
        kk
        for kk in range(1, contact.shape[0])
        if not np.isnan(contact[kk]).any() and ((contact[kk - 1] > 0.5) & (contact[kk] < 0.5)).any()
    ]


def test_v1_body_slots_along_the_scripted_walk(walk_v1: V1Walk) -> None:
    """Joint angles and rates, gravity direction (R(q)ᵀ (0, 0, −1), scipy), base twist, base height, COG relative
    to the stance sole (Pinocchio's COG and sole frame), measured ZMP (Σ f_z r / Σ f_z over the per-point contact
    forces, r each contact sphere's lowest point from Pinocchio) and foot forces / m g (m from Pinocchio's
    inertias) along a scripted, turning walk of two robots with a stop, at 1e-9 relative; the stance foot is the
    reference schedule's, as documented."""
    rec, s = walk_v1, walk_v1.env.observation_structure
    errs: dict = {}
    seen = set()
    for t, row in enumerate(rec.steps):
        for i in range(2):
            st = stance_from_schedule(rec.hist["contact"][i], int(row["k"][i]))
            seen.add(st)
            assert row["ring"]["stance"][i] == st, f"step {t} robot {i}: the reference's stance foot"
            want, _ = rec.kin.body_slots(row["q"][i], row["v"][i], row["forces"][i], st)
            check_slots(row["obs"][i], s, want, errs, where=f"step {t} robot {i}")
    assert seen == {0, 1}
    forces = np.array([r["obs"][:, s["foot_force"]] for r in rec.steps])
    assert forces.max() > 0.8 and forces.min() < 0.05  # single supports (and one foot off the floor) happened
    report("v1 walk, body slots", errs)


def v1_reference_slots(r: dict, command: np.ndarray, o: np.ndarray, yaw: float) -> dict:
    """The v1 reference slots by their definitions, from one robot's online-gait samples ``r`` (stride, steps, com,
    com_vel, zmp, zmp_ahead, mb_zmp, q at its sample) and its command, in the stance sole's frame (origin ``o``,
    heading ``yaw``); the next-step yaw relative to the sole's, wrapped."""
    ph, steps = r["stride"], r["steps"]
    return {
        "phase": [math.sin(2 * math.pi * ph), math.cos(2 * math.pi * ph)],
        "next_steps": np.concatenate(
            [np.append(in_frame(steps[a, :2], o, yaw), wrap(steps[a, 2] - yaw)) for a in range(2)]
        ),
        "command": command,
        "ref_com": in_frame(r["com"][:2], o, yaw),
        "ref_com_vel": along(r["com_vel"], yaw),
        "ref_zmp_ahead": np.concatenate([in_frame(r["zmp"], o, yaw)] + [in_frame(z, o, yaw) for z in r["zmp_ahead"]]),
        "ref_zmp_motion": in_frame(r["mb_zmp"], o, yaw),
        "ref_joint_pos": r["q"][7:],
    }


def test_v1_reference_slots_along_the_scripted_walk(walk_v1: V1Walk) -> None:
    """Stride phase, next two footsteps, command, reference COG and COG velocity, reference ZMP now and ahead,
    the reference motion's multibody ZMP and reference joint angles, each from the online gait's ring at the
    robot's sample (k = t / 5 ms) put in the stance-sole frame (Pinocchio's sole, the schedule's stance foot),
    at 1e-9 relative; the next-step yaw relative to the sole's, wrapped."""
    rec, s = walk_v1, walk_v1.env.observation_structure
    errs: dict = {}
    for t, row in enumerate(rec.steps):
        for i in range(2):
            st = stance_from_schedule(rec.hist["contact"][i], int(row["k"][i]))
            w = rec.kin.world(row["q"][i], row["forces"][i])
            o, yaw = w.sole_xy[st], w.sole_yaw[st]
            r = {n: a[i] for n, a in row["ring"].items()}
            want = v1_reference_slots(r, row["command"][i], o, yaw)
            check_slots(row["obs"][i], s, want, errs, where=f"step {t} robot {i}")
    report("v1 walk, reference slots (rings)", errs)


def test_v1_stride_phase_is_zero_standing_and_advances_one_stride_per_two_steps(walk_v1: V1Walk) -> None:
    """The phase slot (sin 2πφ, cos 2πφ) against φ made from the reference's contact schedule alone: 0 before the
    first lift-off and once standing again; from the n-th lift-off (n = 0, 1, …) φ = (n mod 2)/2 + (k − k_n)/(2 T),
    T the step period (t_single + t_double of the gait) — it advances at 1 / stride period — and the step after the
    last lift-off runs out its period before φ drops to 0."""
    rec, s = walk_v1, walk_v1.env.observation_structure
    T = rec.stride_samples
    errs: dict = {}
    for i in range(2):
        lifts = liftoffs(rec.hist["contact"][i])
        assert len(lifts) >= 4
        assert all(b - a == T for a, b in itertools.pairwise(lifts))  # one step period each
        for t, row in enumerate(rec.steps):
            k = int(row["k"][i])
            n = np.searchsorted(lifts, k, side="right") - 1
            if n < 0 or k >= lifts[n] + T:
                phi = 0.0
            else:
                phi = 0.5 * ((n % 2) + (k - lifts[n]) / T)
            check_slots(
                row["obs"][i],
                s,
                {"phase": [math.sin(2 * math.pi * phi), math.cos(2 * math.pi * phi)]},
                errs,
                atol=1e-12,
                where=f"step {t} robot {i}",
            )
    standing = [r["obs"][0, s["phase"]] for r in rec.steps[:10]] + [r["obs"][0, s["phase"]] for r in rec.steps[-5:]]
    np.testing.assert_array_equal(np.array(standing), [[0.0, 1.0]] * len(standing))
    report("v1 walk, phase from the contact schedule", errs)


def test_v1_next_steps_are_the_footholds_that_follow(walk_v1: V1Walk) -> None:
    """The next_steps slot (stance frame) against the next two footholds the reference actually places after
    the robot's sample (the feet in its schedule when they land), while the command is held (robot 0 until its
    stop, robot 1 throughout): the plan made now is the walk that follows."""
    rec, s = walk_v1, walk_v1.env.observation_structure
    errs: dict = {}
    checked = 0
    for i in range(2):
        lands = landings(rec.hist["contact"][i], rec.hist["feet"][i])
        for t, row in enumerate(rec.steps):
            k = int(row["k"][i])
            nxt = [p for kk, p in lands if kk > k][:2]
            later = [kk for kk, _ in lands if kk > k][:2]
            if len(nxt) < 2 or (i == 0 and later[1] >= rec.stop_sample) or k < rec.settle:
                continue
            st = stance_from_schedule(rec.hist["contact"][i], k)
            w = rec.kin.world(row["q"][i], row["forces"][i])
            o, yaw = w.sole_xy[st], w.sole_yaw[st]
            want = np.concatenate([np.append(in_frame(p[:2], o, yaw), wrap(p[2] - yaw)) for p in nxt])
            check_slots(row["obs"][i], s, {"next_steps": want}, errs, where=f"step {t} robot {i}")
            checked += 1
    assert checked > 300
    report("v1 walk, next steps against the footholds placed later", errs)


def test_v1_reference_zmp_ahead_is_the_zmp_that_follows(walk_v1: V1Walk) -> None:
    """ref_zmp_ahead's +0.1, +0.2, +0.4 s entries (as planned now) against the reference ZMP the gait makes
    0.1, 0.2, 0.4 s later (its schedule's sample k + round(d / dt)) while the command is held, and the entry now
    against the reference ZMP of sample k; stance frame."""
    rec, s = walk_v1, walk_v1.env.observation_structure
    dt = rec.env.core.params.dt
    shifts = [0] + [round(d / dt) for d in AHEAD_S]
    zh = rec.hist["zmp"]
    errs: dict = {}
    checked = 0
    for i in range(2):
        for t, row in enumerate(rec.steps):
            k = int(row["k"][i])
            if k + shifts[-1] >= zh.shape[1] or np.isnan(zh[i, k + shifts[-1]]).any():
                continue
            if i == 0 and k + shifts[-1] >= rec.stop_sample:
                continue
            st = stance_from_schedule(rec.hist["contact"][i], k)
            w = rec.kin.world(row["q"][i], row["forces"][i])
            o, yaw = w.sole_xy[st], w.sole_yaw[st]
            want = np.concatenate([in_frame(zh[i, k + d], o, yaw) for d in shifts])
            check_slots(row["obs"][i], s, {"ref_zmp_ahead": want}, errs, where=f"step {t} robot {i}")
            checked += 1
    assert checked > 300
    report("v1 walk, ZMP ahead against the ZMP made later", errs)


def test_v1_reference_com_velocity_is_the_rate_of_the_reference_com(walk_v1: V1Walk) -> None:
    """ref_com_vel (stance axes) against the central difference (c_{k+1} − c_{k−1}) / 2dt of the reference COG
    samples, within the difference's own error dt²/6·|c'''| (c''' from the samples' third differences, × 2)."""
    rec, s = walk_v1, walk_v1.env.observation_structure
    dt = rec.env.core.params.dt
    worst = 0.0
    for t, row in enumerate(rec.steps[1:], start=1):
        c = row["com_near"][:, :, :2]  # (5, N, 2): samples k−2 … k+2
        for i in range(2):
            st = stance_from_schedule(rec.hist["contact"][i], int(row["k"][i]))
            w = rec.kin.world(row["q"][i], row["forces"][i])
            fd = (c[3, i] - c[1, i]) / (2 * dt)
            jerk = (
                max(
                    np.abs(c[4, i] - 3 * c[3, i] + 3 * c[2, i] - c[1, i]).max(),
                    np.abs(c[3, i] - 3 * c[2, i] + 3 * c[1, i] - c[0, i]).max(),
                )
                / dt**3
            )
            tol = 2.0 * dt**2 / 6.0 * jerk + 1e-9
            err = float(np.abs(row["obs"][i, s["ref_com_vel"]] - along(fd, w.sole_yaw[st])).max())
            worst = max(worst, err / tol)
            assert err <= tol, f"step {t} robot {i}: ref_com_vel − FD = {err:.3g} > {tol:.3g}"
    speeds = np.array([np.linalg.norm(r["obs"][:, s["ref_com_vel"]], axis=1) for r in rec.steps])
    assert speeds.max() > 0.1
    print(f"\nv1 ref_com_vel against the FD of the reference COG: worst error / bound = {worst:.2f}")


def test_v1_reference_multibody_zmp_is_pinocchios(walk_v1: V1Walk) -> None:
    """ref_zmp_motion against the ZMP of the reference motion by Pinocchio's RNEA: v and a of the reference by
    central differences of its samples k−2 … k+2 (base twist R_kᵀ Δp / 2dt and log(R_{k−1}ᵀ R_{k+1}) / 2dt, a the
    central difference of v; the definition of ``configuration_rates``), the base wrench moved to the world and
    the point of the floor (z = 0) about which it has no horizontal moment; stance frame."""
    rec, s = walk_v1, walk_v1.env.observation_structure
    pp, kin = rec.kin.pp, rec.kin
    dt = rec.env.core.params.dt
    errs: dict = {}

    def rates(q0, q1, q2, h):
        R1 = Rotation.from_quat(q1[3:7])
        v = np.zeros(pp.model.nv)
        v[:3] = R1.inv().apply(q2[:3] - q0[:3]) / h
        v[3:6] = (Rotation.from_quat(q0[3:7]).inv() * Rotation.from_quat(q2[3:7])).as_rotvec() / h
        v[6:] = (q2[7:] - q0[7:]) / h
        return v

    for t, row in enumerate(rec.steps[1:], start=1):
        for i in range(2):
            qs = row["q_near"][:, i]
            vm, vc, vp = (
                rates(qs[0], qs[1], qs[2], 2 * dt),
                rates(qs[1], qs[2], qs[3], 2 * dt),
                rates(qs[2], qs[3], qs[4], 2 * dt),
            )
            a = (vp - vm) / (2 * dt)
            wb = pin.rnea(pp.pmodel, pp.pdata, pp.q_to_pin(qs[2]), pp.v_to_pin(vc), pp.v_to_pin(a))[:6]
            R = Rotation.from_quat(qs[2, 3:7])
            f = R.apply(wb[:3])
            tau = R.apply(wb[3:]) + np.cross(qs[2, :3], f)  # about the world origin
            zmp = np.array([-tau[1] / f[2], tau[0] / f[2]])
            st = stance_from_schedule(rec.hist["contact"][i], int(row["k"][i]))
            w = kin.world(row["q"][i], row["forces"][i])
            check_slots(
                row["obs"][i],
                s,
                {"ref_zmp_motion": in_frame(zmp, w.sole_xy[st], w.sole_yaw[st])},
                errs,
                atol=1e-9,
                where=f"step {t} robot {i}",
            )
    report("v1 walk, multibody ZMP of the reference (Pinocchio RNEA)", errs)


# ---------------------------------------------------------------------------------------------------------------
# random states


def random_pose(
    q: np.ndarray,
    rng: np.random.Generator,
    model: dyn.Model,
    yaw: float | None = None,
    tilt: float = 0.2,
    joints: float = 0.3,
) -> np.ndarray:
    """q turned about its pelvis by ``yaw`` (default random) and a random tilt, joints moved at random within
    their limits."""
    q = q.copy()
    yaw = rng.uniform(-np.pi, np.pi) if yaw is None else yaw
    turn = Rotation.from_euler("z", yaw) * Rotation.from_rotvec(rng.normal(0.0, tilt, 3))
    q[3:7] = (turn * Rotation.from_quat(q[3:7])).as_quat()
    q[7:] = np.clip(q[7:] + rng.uniform(-joints, joints, model.njoints), model.q_lower, model.q_upper)
    return q


def test_v1_every_slot_on_random_perturbed_states(rh1_pin: PinPair) -> None:
    """Every slot on random seeded states: two robots reset with ± 0.1 rad noise under drawn commands, stepped
    under random residual actions, then one robot moved to a random pose (any heading, tilted, random joints and
    twist) on the floor or in the air (ZMP 0, no foot force); the other as it is. Body slots from Pinocchio and
    the contact forces, reference slots from the rings in the stance frame (1e-9 relative)."""
    env = Rh1WalkV1VectorEnv(2, parallel=False, reset_noise_scale=0.1)
    core, s = env.core, env.observation_structure
    kin = Kinematics(rh1_pin, core.sim)
    rng = np.random.default_rng(2024)
    errs: dict = {}
    airborne = 0
    for trial in range(6):
        env.reset(seed=[40 + 2 * trial, 41 + 2 * trial])
        for _ in range(int(rng.integers(0, 40))):
            core.apply(rng.uniform(-0.3, 0.3, (2, core.n_action)))
        q = random_pose(core.sim.q[1], rng, core.model)
        v = np.concatenate([rng.normal(0.0, 0.5, 6), rng.normal(0.0, 1.0, core.nj)])
        if trial % 3 == 2:
            q[2] += 0.5
            core.sim.reset_robot(1, q, v)
            airborne += 1
        else:
            core.sim.reset_robot_on_floor(1, q, v)
        obs = core.evaluate()[0]
        k = core.sample_index()
        for i in range(2):
            qi, vi, fi = core.sim.q[i].copy(), core.sim.v[i].copy(), core.sim.contact_force[i].copy()
            st = int(core.gen.sample("stance", k[i], [i])[0])
            want, w = kin.body_slots(qi, vi, fi, st)
            if i == 1 and trial % 3 == 2:
                assert w.zmp is None and not want["foot_force"].any()
            o, yaw = w.sole_xy[st], w.sole_yaw[st]
            S = {
                n: core.gen.sample(n, k[i], [i])[0]
                for n in ("com", "com_vel", "zmp", "zmp_ahead", "steps", "stride", "mb_zmp", "q")
            }
            want |= v1_reference_slots(S, core.gen.command[i], o, yaw)
            assert set(want) == set(s)
            check_slots(obs[i], s, want, errs, where=f"trial {trial} robot {i}")
    assert airborne == 2
    report("v1 random states, every slot", errs)


def test_v1_next_step_yaw_is_relative_after_turning_past_pi(rh1_pin: PinPair) -> None:
    """Started 10 s into a walk turning at 0.4 rad/s (reference state initialisation), the headings of the
    planned steps are beyond π while the sole's measured heading is wrapped to (−π, π]: the next-step yaw slot
    is still the relative yaw, wrap(ψ_step − ψ_sole), small in a walk."""
    env = Rh1WalkV1VectorEnv(1, parallel=False, reference_init=(10.0, 10.0), reset_noise_scale=0.0)
    core, s = env.core, env.observation_structure
    kin = Kinematics(rh1_pin, core.sim)
    env.reset(seed=0, options={"command": [0.1, 0.0, 0.4]})
    obs = core.evaluate()[0]
    k = core.sample_index()[0]
    steps = core.gen.sample("steps", k, [0])[0]
    assert steps[:, 2].min() > np.pi  # the plan's headings are unwrapped
    st = int(core.gen.sample("stance", k, [0])[0])
    w = kin.world(core.sim.q[0], core.sim.contact_force[0])
    o, yaw = w.sole_xy[st], w.sole_yaw[st]
    assert yaw < 0.0  # the stance sole's heading, past π, reads as an angle below −π + 1
    want = np.concatenate([np.append(in_frame(steps[a, :2], o, yaw), wrap(steps[a, 2] - yaw)) for a in range(2)])
    check_slots(obs[0], s, {"next_steps": want}, {})
    assert np.all(np.abs(obs[0, s["next_steps"]][2::3]) < 1.0)


def test_v1_base_twist_is_the_body_twist_by_finite_differences(walk_v1: V1Walk) -> None:
    """base_lin_vel and base_ang_vel against finite differences of the pelvis pose: from recorded walk states and
    random ones, one step of h = 1e-6 s and one of 2h of the same simulator (one substep, no PD): R₀ᵀ (p_h − p₀) / h
    and log(R₀ᵀ R_h) / h (scipy). Their error is first order, c h (the step's acceleration, ω × v / 2); the
    Richardson value 2 FD(h) − FD(2h) must match within 1e-6 and FD(h) within 2 |FD(2h) − FD(h)| + 1e-8."""
    rec, s = walk_v1, walk_v1.env.observation_structure
    h = 1e-6
    sims = {d: dyn.BatchSimulator(1, dt=d, parallel=False) for d in (h, 2 * h)}
    rng = np.random.default_rng(5)
    cases = []
    for t in (40, 95, 150, 230, 300):
        for i in range(2):
            cases.append((rec.steps[t]["state"][i], rec.steps[t]["obs"][i]))
    env = Rh1WalkV1VectorEnv(1, parallel=False)
    env.reset(seed=3)
    core = env.core
    for _ in range(4):
        q = random_pose(core.sim.q[0], rng, core.model)
        v = np.concatenate([rng.normal(0.0, 0.5, 6), rng.normal(0.0, 1.0, core.nj)])
        core.sim.reset_robot_on_floor(0, q, v)
        cases.append((core.sim.states[0].copy(), core.evaluate()[0][0]))
    worst = {"lin": 0.0, "ang": 0.0, "lin_fd": 0.0, "ang_fd": 0.0}
    nq = core.model.nq
    for state, obs in cases:
        fd = {}
        for d, sim in sims.items():
            sim.states[0] = state
            sim.step(n_substeps=1)
            q0, q1 = state[:nq], sim.q[0]
            R0 = Rotation.from_quat(q0[3:7])
            lin = R0.inv().apply(q1[:3] - q0[:3]) / d
            ang = (R0.inv() * Rotation.from_quat(q1[3:7])).as_rotvec() / d
            fd[d] = np.concatenate([lin, ang])
        rich = 2 * fd[h] - fd[2 * h]
        got = np.concatenate([obs[s["base_lin_vel"]], obs[s["base_ang_vel"]]])
        for part, sl in (("lin", slice(0, 3)), ("ang", slice(3, 6))):
            e_rich = float(np.abs(got[sl] - rich[sl]).max())
            e_fd = float(np.abs(got[sl] - fd[h][sl]).max())
            bound = 2 * float(np.abs(fd[2 * h][sl] - fd[h][sl]).max()) + 1e-8
            worst[part] = max(worst[part], e_rich)
            worst[part + "_fd"] = max(worst[part + "_fd"], e_fd / bound)
            assert e_rich <= 1e-6, f"{part}: Richardson FD − obs = {e_rich:.3g}"
            assert e_fd <= bound, f"{part}: FD(h) − obs = {e_fd:.3g} > {bound:.3g}"
    print(
        f"\nbase twist vs FD: Richardson error lin {worst['lin']:.2e}, ang {worst['ang']:.2e}; "
        f"FD(h) error / bound lin {worst['lin_fd']:.2f}, ang {worst['ang_fd']:.2f}"
    )


def test_single_env_float32_observation(rh1_pin: PinPair) -> None:
    """The single env's float32 observation (gymnasium.make path) against the definitions at float32 rounding
    (relative 2e-7 of each slot's scale, + 1e-7): reset and a few zero-action steps of a commanded walk."""
    env = Rh1WalkV1Env()
    core, s = env.core, env.observation_structure
    kin = Kinematics(rh1_pin, core.sim)
    obs, _ = env.reset(seed=11, options={"command": [0.15, -0.05, 0.2]})
    errs: dict = {}
    for t in range(6):
        assert obs.dtype == np.float32
        k = core.sample_index()[0]
        st = int(core.gen.sample("stance", k, [0])[0])
        want, w = kin.body_slots(core.sim.q[0], core.sim.v[0], core.sim.contact_force[0], st)
        o, yaw = w.sole_xy[st], w.sole_yaw[st]
        S = {n: core.gen.sample(n, k, [0])[0] for n in ("com", "zmp", "q", "stride")}
        want |= {
            "command": [0.15, -0.05, 0.2],
            "ref_com": in_frame(S["com"][:2], o, yaw),
            "ref_joint_pos": S["q"][7:],
            "phase": [math.sin(2 * math.pi * S["stride"]), math.cos(2 * math.pi * S["stride"])],
        }
        check_slots(obs.astype(float), s, want, errs, rel=2e-7, atol=1e-7, where=f"step {t}")
        obs, *_ = env.step(np.zeros(21))


# ---------------------------------------------------------------------------------------------------------------
# Rh1Walk-v0


def v0_stance(phase: np.ndarray, k: int) -> int:
    """The documented v0 stance foot at sample k from the ReferenceGait's phase codes (1 left on the floor,
    2 right): in double support the foot of the next single support."""
    nxt = np.flatnonzero(phase[k:] != 0)
    assert nxt.size, "after the last single support the documentation names no stance foot"
    return 0 if phase[k + nxt[0]] == 1 else 1


def v0_reference_slots(ref, k: int, t: float, o: np.ndarray, yaw: float) -> dict:
    """v0's reference slots from the episode's ReferenceGait at sample k (time t) in the frame (o, yaw)."""
    T = len(ref)
    ks = [k] + [min(k + round(d / ref.dt), T - 1) for d in AHEAD_S]
    steps = ref.plan.footsteps[2:]  # the two feet of the initial stance are not steps
    nxt = [p for p in steps if p.t_land > t + 1e-9][:2]
    while len(nxt) < 2:
        nxt.append(steps[-1])
    lift = np.flatnonzero((ref.phase[1:] != 0) & (ref.phase[:-1] == 0))[0] + 1  # the first lift-off
    p = ref.params
    phi = (max(t - ref.t[lift], 0.0) / (2 * (p.t_single + p.t_double))) % 1.0
    return {
        "phase": [math.sin(2 * math.pi * phi), math.cos(2 * math.pi * phi)],
        "next_steps": np.concatenate([np.append(in_frame(f.xy, o, yaw), wrap(f.yaw - yaw)) for f in nxt]),
        "ref_com_ahead": np.concatenate([in_frame(ref.com[kk, :2], o, yaw) for kk in ks]),
        "ref_zmp_ahead": np.concatenate([in_frame(ref.zmp[kk], o, yaw) for kk in ks]),
        "ref_joint_pos": ref.q[k, 7:],
    }


def test_v0_every_slot_along_a_scripted_walk_and_on_random_states(rh1_pin: PinPair) -> None:
    """Rh1Walk-v0: every slot along a scripted walk of two robots on their drawn gaits, then on random states
    (one robot moved to a random pose and twist), against the definitions: body slots as for v1; phase from the
    first lift-off of the ReferenceGait's schedule (one stride = two steps); next two footsteps = the plan's
    first two footsteps landing after t; reference COG and ZMP at t and t + 0.1, 0.2, 0.4 s and the reference
    joint angles at sample round(t / dt), in the stance frame (ReferenceGait's phase codes), 1e-9 relative."""
    from agents.scripted import ScriptedPolicy

    env = Rh1WalkVectorEnv(2, parallel=False)
    core, s = env.core, env.observation_structure
    kin = Kinematics(rh1_pin, core.sim)
    env.reset(seed=[21, 22], options={"gait": [None, {"turn_per_step": 0.25, "n_steps": 6}]})
    policy = ScriptedPolicy(env)
    obs = core.evaluate()[0]
    errs: dict = {}
    rng = np.random.default_rng(9)
    seen = set()
    n_steps = 140
    for t in range(n_steps + 1):
        if t == n_steps:  # random poses at the end
            # robot 0: anywhere; robot 1 (a turning gait): turned until its stance sole heads 0.3 rad past the
            # antipode of its next step, so that ψ_step − ψ_sole lies beyond ±π and the relative yaw must wrap
            ref = core.gaits[1].ref
            time, k = t * core.control_dt, round(t * core.control_dt / ref.dt)
            st = v0_stance(ref.phase, k)
            y = next(f.yaw for f in ref.plan.footsteps[2:] if f.t_land > time + 1e-9)
            assert abs(y) > 0.4
            s0 = kin.world(core.sim.q[1], core.sim.contact_force[1]).sole_yaw[st]
            target = y - np.sign(y) * (np.pi + 0.3)
            for i, yaw, tilt, joints in ((0, None, 0.2, 0.3), (1, target - s0, 0.0, 0.0)):
                q = random_pose(core.sim.q[i], rng, core.model, yaw, tilt, joints)
                clock = core.sim.time[i]  # v0 reads its reference at the simulator's clock, which a reset zeroes
                core.sim.reset_robot_on_floor(i, q, np.concatenate([rng.normal(0, 0.5, 6), rng.normal(0, 1, 21)]))
                core.sim.time[i] = clock
            obs = core.evaluate()[0]
            assert abs(y - kin.world(core.sim.q[1], core.sim.contact_force[1]).sole_yaw[st]) > np.pi
        time = t * core.control_dt
        for i in range(2):
            ref = core.gaits[i].ref
            k = round(time / ref.dt)
            st = v0_stance(ref.phase, k)
            seen.add(st)
            want, w = kin.body_slots(core.sim.q[i], core.sim.v[i], core.sim.contact_force[i], st)
            want |= v0_reference_slots(ref, k, time, w.sole_xy[st], w.sole_yaw[st])
            assert set(want) == set(s)
            check_slots(obs[i], s, want, errs, where=f"step {t} robot {i}")
        if t < n_steps:
            obs, _, term, _, _ = core.evaluate(core.apply(policy(obs)))
            assert not term.any()
    assert seen == {0, 1}
    report("v0 walk and random states, every slot", errs)
