"""Every default reward term of Rh1Walk-v0 and Rh1Walk-v1 and v1's measured velocity against their documented
definitions (the "Rewards" tables of ``rh1_env.walk_env`` and ``rh1_env.command_env``), recomputed here in numpy
from quantities found independently of the env's kernels and measurements:

* the state: the simulator's public ``q`` and ``v`` only;
* COG, sole positions, the contact spheres' lowest points, the pelvis rotation and its world angular velocity:
  Pinocchio on the same URDF (``tests/pin_helpers.py``);
* the measured ZMP: Σ f_z r / Σ f_z over the simulator's per-point contact forces (``sim.contact_force``) at
  those points; the effort limits: Pinocchio's model of the URDF;
* the references: v0 ``WalkCore.gaits[i].ref`` (the episode's ``ReferenceGait``) at sample t / dt, v1 the
  online generator's samples (``gen.sample``) at ``CommandCore.sample_index()``.

Terms: zmp, com, joints, feet, progress, alive, torque, energy (v0 and v1), velocity and yaw_rate (v1), with
distinct non-default weights and scales (a swapped term, weight or scale fails) on perturbed random states and
along the scripted walk, and once at the defaults of the docstring tables. The joint torques the torque and
energy terms read (``sim.applied_torque``) are checked against the PD law and, in torque mode, against
effort · a. The other v1 terms are in ``tests/test_reward_v1.py``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from agents.scripted import ScriptedPolicy
from rh1_env import command_env, walk_env
from rh1_env.command_env import Rh1WalkV1VectorEnv
from rh1_env.core import REWARD_TERMS, SCALED_TERMS
from rh1_env.vector_env import Rh1WalkVectorEnv

from .pin_helpers import ContactKinematics, PinPair

V0_TERMS = ("zmp", "com", "joints", "feet", "progress", "alive", "torque", "energy")
V1_TERMS = (*V0_TERMS, "velocity", "yaw_rate")
# distinct weights and scales: a term computed with another's weight or scale, or two terms swapped, fails
WEIGHTS = {
    "zmp": 1.1,
    "com": 0.9,
    "joints": 0.7,
    "feet": 0.6,
    "progress": 1.3,
    "alive": 0.8,
    "torque": 0.35,
    "energy": 0.045,
    "velocity": 1.7,
    "yaw_rate": 0.55,
}
SCALES = {"zmp": 0.08, "com": 0.07, "joints": 0.3, "feet": 0.06, "velocity": 0.4, "yaw_rate": 0.5}


def documented_defaults() -> tuple[dict, dict]:
    """The default weight of v0's eight terms and v1's velocity and yaw_rate, and the σ of their exp kernels, read
    from the env docstrings' Rewards tables (``| term | weight | exp(−… / σ²) … |``): the documented definition."""
    weights, scales = {}, {}
    for doc in (walk_env.__doc__, command_env.__doc__):
        for row in re.finditer(r"^\| (\w+) \| ([\d.]+) \| (.*) \|$", doc, re.M):
            weights[row[1]] = float(row[2])
            sigma = re.match(r"exp\(.*? / ([\d.]+)²\)", row[3])
            if sigma:
                scales[row[1]] = float(sigma[1])
    terms = (*REWARD_TERMS, "velocity", "yaw_rate")
    assert set(terms) <= set(weights), set(terms) - set(weights)
    return {k: weights[k] for k in terms}, {k: scales[k] for k in SCALED_TERMS if k in terms}


DOC_WEIGHTS, DOC_SCALES = documented_defaults()
GAITS = [
    {"n_steps": 6, "step_length": 0.12, "step_width": 0.18, "turn_per_step": 0.1},
    {"n_steps": 7, "step_length": 0.08, "step_width": 0.19, "turn_per_step": -0.1},
]
COMMANDS = np.array([[0.25, 0.05, 0.35], [0.15, -0.08, -0.3], [-0.05, 0.1, 0.2]])
RTOL, ATOL = 1e-9, 1e-12


@dataclass
class Measured:
    """One robot's quantities from its (q, v) by Pinocchio and from the per-point contact forces."""

    com: np.ndarray  # (3,) world
    soles: np.ndarray  # (2, 2) sole frame origins (x, y), left and right
    zmp: np.ndarray | None  # (2,) Σ f_z r / Σ f_z, None off the floor
    yaw: float  # heading of the pelvis x axis in the floor plane
    omega: np.ndarray  # (3,) pelvis angular velocity, world frame
    tilt: float  # angle between the pelvis z axis and the world's
    height: float  # pelvis above the floor
    non_foot: bool  # a contact point of a non-foot link pressed on the floor
    theta: np.ndarray
    theta_dot: np.ndarray


class Oracle(ContactKinematics):
    """The shared Pinocchio oracle (``tests/pin_helpers.py``), read as the reward terms need it, and the URDF's
    effort limits."""

    def __init__(self, pair: PinPair, sim) -> None:
        super().__init__(pair, sim)
        self.effort = np.asarray(pair.pmodel.effortLimit)[pair.perm_v[6:]]

    def measure(self, q: np.ndarray, v: np.ndarray, forces: np.ndarray) -> Measured:
        w = self.world(q, forces, v)
        R = w.pelvis
        return Measured(
            com=w.com,
            soles=w.sole_xy,
            zmp=w.zmp,
            yaw=float(np.arctan2(R[1, 0], R[0, 0])),
            omega=w.omega,
            tilt=float(np.arccos(np.clip(R[2, 2], -1.0, 1.0))),
            height=float(q[2] - self.floor),
            non_foot=w.non_foot,
            theta=q[7:].copy(),
            theta_dot=v[6:].copy(),
        )


@dataclass
class Reference:
    """The reference at the robot's sample now (and one control period before, for progress)."""

    q: np.ndarray  # joint angles
    com: np.ndarray  # (3,)
    com_prev: np.ndarray  # (3,) one control period earlier
    zmp: np.ndarray  # (2,)
    soles: np.ndarray  # (2, 2)


def heading_velocity(com: np.ndarray, com_prev: np.ndarray, yaw: float, dt: float) -> np.ndarray:
    """The COG displacement over the control period / dt, rotated into the pelvis heading frame (x, y)."""
    d = (com[:2] - com_prev[:2]) / dt
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])


def expected_terms(
    m: Measured,
    com_prev: np.ndarray,
    ref: Reference,
    tau: np.ndarray,
    effort: np.ndarray,
    done: bool,
    dt: float,
    w: dict,
    s: dict,
    command: np.ndarray | None = None,
) -> dict[str, float]:
    """The docstring tables' terms, weighted (``command`` given: with v1's velocity and yaw_rate)."""
    out = {}
    if m.zmp is None:
        out["zmp"] = w["zmp"] * np.exp(-4.0)  # the table's 0.018 (at weight 1) when airborne
    else:
        out["zmp"] = w["zmp"] * np.exp(-np.sum((m.zmp - ref.zmp) ** 2) / s["zmp"] ** 2)
    out["com"] = w["com"] * np.exp(-np.sum((m.com - ref.com) ** 2) / s["com"] ** 2)
    out["joints"] = w["joints"] * np.exp(-np.sum((m.theta - ref.q) ** 2) / s["joints"] ** 2)
    out["feet"] = w["feet"] * np.exp(-np.sum((m.soles - ref.soles) ** 2) / s["feet"] ** 2)
    # progress: the COG displacement along the reference's (horizontal), / the reference's; 0 while it stands
    dr = ref.com[:2] - ref.com_prev[:2]
    n = float(dr @ dr)
    prog = float(np.clip((m.com[:2] - com_prev[:2]) @ dr / n, -1.0, 1.5)) if n > 1e-10 else 0.0
    out["progress"] = w["progress"] * prog
    out["alive"] = 0.0 if done else w["alive"]
    out["torque"] = -w["torque"] * np.mean((tau / effort) ** 2)
    out["energy"] = -w["energy"] * np.sum(np.abs(tau * m.theta_dot)) * dt
    if command is not None:
        vel = heading_velocity(m.com, com_prev, m.yaw, dt)
        out["velocity"] = w["velocity"] * np.exp(-np.sum((vel - command[:2]) ** 2) / s["velocity"] ** 2)
        out["yaw_rate"] = w["yaw_rate"] * np.exp(-((m.omega[2] - command[2]) ** 2) / s["yaw_rate"] ** 2)
    return out


def fell(m: Measured, cfg) -> bool:
    """v0's termination (walk_env docstring): pelvis too low, tilted too far, a non-foot link on the floor."""
    return (
        m.height < cfg.min_pelvis_height or m.tilt > cfg.max_tilt or (cfg.terminate_on_non_foot_contact and m.non_foot)
    )


class Checker:
    """Follows a vector env step by step: the previous COG of every robot (from q), and the checks."""

    def __init__(self, env, pair: PinPair, weights: dict, scales: dict, v1: bool) -> None:
        self.env, self.core, self.v1 = env, env.core, v1
        self.oracle = Oracle(pair, self.core.sim)
        self.w, self.s = weights, scales
        self.dt = self.core.control_dt
        N = self.core.num_envs
        self.steps = np.zeros(N, dtype=np.int64)
        self.prev = np.zeros((N, 3))
        self.stats = {"progress_nonzero": 0, "airborne": 0, "done": 0, "checked": 0}
        self.errors: dict[str, float] = {}

    def measure(self, i: int) -> Measured:
        sim = self.core.sim
        return self.oracle.measure(sim.q[i].copy(), sim.v[i].copy(), sim.contact_force[i].copy())

    def after_reset(self) -> None:
        self.steps[:] = 0
        for i in range(self.core.num_envs):
            self.prev[i] = self.measure(i).com
        if self.v1:
            self.k_prev = self.core.sample_index().copy()

    def reference(self, i: int) -> Reference:
        core = self.core
        if not self.v1:
            ref = core.gaits[i].ref
            back = round(self.dt / ref.dt)
            k = min(round(self.steps[i] * self.dt / ref.dt), len(ref) - 1)
            kp = max(k - back, 0)
            soles = np.array([ref.left[k, :2], ref.right[k, :2]])
            return Reference(ref.q[k, 7:], ref.com[k], ref.com[kp], ref.zmp[k], soles)
        gen = core.gen
        k = int(core.sample_index()[i])
        kp = max(k - round(self.dt / gen.params.dt), 0)
        rows = [i]
        return Reference(
            gen.sample("q", k, rows)[0, 7:],
            gen.sample("com", k, rows)[0],
            gen.sample("com", kp, rows)[0],
            gen.sample("zmp", k, rows)[0],
            gen.sample("feet", k, rows)[0, :, :2],
        )

    def check(self, reward, terminated, info, command: np.ndarray | None = None) -> None:
        """The info terms, reward and terminated of the step just taken against the oracle; moves the previous
        COG on."""
        core = self.core
        self.steps += 1
        if self.v1:
            k = core.sample_index()
            np.testing.assert_array_equal(k - self.k_prev, core.chunks)
            self.k_prev = k.copy()
        tau = core.sim.applied_torque
        for i in range(core.num_envs):
            m = self.measure(i)
            done = fell(m, core.config) or bool(info["diverged"][i])
            assert bool(terminated[i]) == done, (i, m.height, m.tilt, m.non_foot)
            ref = self.reference(i)
            cmd = None if command is None else command[i]
            want = expected_terms(
                m, self.prev[i], ref, tau[i].copy(), self.oracle.effort, done, self.dt, self.w, self.s, cmd
            )
            for t, x in want.items():
                got = float(info[f"reward_{t}"][i])
                np.testing.assert_allclose(got, x, rtol=RTOL, atol=ATOL, err_msg=f"robot {i} term {t}")
                self.errors[t] = max(self.errors.get(t, 0.0), abs(got - x) / max(abs(x), 1e-300))
            np.testing.assert_allclose(reward[i], sum(want.values()), rtol=RTOL, atol=ATOL)
            if self.v1:
                vel = heading_velocity(m.com, self.prev[i], m.yaw, self.dt)
                np.testing.assert_allclose(info["command"][i], command[i], rtol=0, atol=0)
                np.testing.assert_allclose(info["velocity"][i], [*vel, m.omega[2]], rtol=RTOL, atol=ATOL)
            self.prev[i] = m.com
            self.stats["progress_nonzero"] += int(want["progress"] != 0.0)
            self.stats["airborne"] += int(m.zmp is None)
            self.stats["done"] += int(done)
            self.stats["checked"] += 1


def _v0_env(n: int, **kwargs) -> Rh1WalkVectorEnv:
    return Rh1WalkVectorEnv(n, parallel=False, max_episode_steps=None, **kwargs)


def _v1_env(n: int, **kwargs) -> Rh1WalkV1VectorEnv:
    return Rh1WalkV1VectorEnv(n, parallel=False, max_episode_steps=None, **kwargs)


def _perturb(core, rng: np.random.Generator, i: int, tilt: float = 0.05, lift: float = 0.0) -> None:
    """Robot i's state in the simulator moved by random joint angles and rates, a pelvis rotation of ``tilt``
    rad about a random horizontal axis, a random base twist and ``lift`` metres up (its clock and the env's
    untouched)."""
    sim = core.sim
    q, v = sim.q[i].copy(), sim.v[i].copy()
    m = core.model
    q[7:] = np.clip(q[7:] + rng.uniform(-0.05, 0.05, m.njoints), m.q_lower, m.q_upper)
    a = rng.uniform(0.0, 2.0 * np.pi)
    turn = Rotation.from_rotvec(tilt * np.array([np.cos(a), np.sin(a), 0.0]))
    q[3:7] = (turn * Rotation.from_quat(q[3:7])).as_quat()
    q[2] += lift
    v[:3] += rng.normal(0.0, 0.2, 3)
    v[3:6] += rng.normal(0.0, 0.6, 3)
    v[6:] += rng.normal(0.0, 0.5, m.njoints)
    sim.states[i, : m.nq] = q
    sim.states[i, m.nq : m.nq + m.nv] = v


def _random_state_rounds(env, checker: Checker, rng: np.random.Generator, rounds: int, command=None) -> None:
    """``rounds`` times: every robot perturbed, one step with random actions, all terms checked; in the last round
    robot 1 is lifted 0.3 m and tilted beyond ``max_tilt`` (airborne, terminated) and robot 2 lifted (airborne)."""
    N = env.num_envs
    for r in range(rounds):
        last = r == rounds - 1
        for i in range(N):
            if last and i == 1:
                _perturb(env.core, rng, i, tilt=0.5, lift=0.3)
            elif last and i == 2:
                _perturb(env.core, rng, i, lift=0.3)
            else:
                _perturb(env.core, rng, i)
        _, reward, term, _, info = env.step(rng.uniform(-0.6, 0.6, (N, env.core.n_action)))
        checker.check(reward, term, info, command)
        if not last:
            assert not term.any()
    assert checker.stats["airborne"] >= 2 and checker.stats["done"] >= 1


def test_v0_terms_on_random_states(rh1_pin) -> None:
    """Rh1Walk-v0, three robots walking their gaits (12 steps of the zero action into the walk), then five rounds
    of random perturbed states (joint angles and rates, pelvis tilt, base twist) each stepped once with random
    actions: the eight weighted terms and the reward equal the docstring formulas on Pinocchio's COG, soles and
    contact points and the reference gait at t / dt; the last round has airborne and tilted (terminated) robots."""
    env = _v0_env(3, reward_weights=WEIGHTS, reward_scales=SCALES, max_tilt=0.3)
    env.reset(seed=[5, 6, 7], options={"gait": [*GAITS, GAITS[0]]})
    ck = Checker(env, rh1_pin, WEIGHTS, SCALES, v1=False)
    ck.after_reset()
    for _ in range(12):
        _, reward, term, _, info = env.step(np.zeros((3, 21)))
        ck.check(reward, term, info)
    _random_state_rounds(env, ck, np.random.default_rng(1), 5)
    assert ck.stats["progress_nonzero"] >= 30


def test_v1_terms_and_velocity_on_random_states(rh1_pin) -> None:
    """Rh1Walk-v1, three robots started 1.5–2.5 s into walks of three commands (turning, so their headings are
    0.1–0.4 rad off the world's), five rounds of random perturbed states stepped once with random actions: the ten
    weighted terms, the reward, and ``info["velocity"]`` equal the docstring definitions — v the Pinocchio COG's
    displacement over the control period / dt in the pelvis heading frame, ω_z the pelvis's world-frame angular
    velocity about z from Pinocchio's twist of (q, v) — with the generator's reference at ``sample_index()``."""
    env = _v1_env(3, reward_weights=WEIGHTS, reward_scales=SCALES, max_tilt=0.3, reference_init=(1.5, 2.5))
    env.reset(seed=[5, 6, 7], options={"command": COMMANDS})
    ck = Checker(env, rh1_pin, WEIGHTS, SCALES, v1=True)
    ck.after_reset()
    yaw = [ck.measure(i).yaw for i in range(3)]
    assert max(abs(y) for y in yaw) > 0.1  # the heading frame differs from the world's
    _random_state_rounds(env, ck, np.random.default_rng(2), 5, COMMANDS)
    assert ck.stats["progress_nonzero"] >= 12


def _scripted_walk(env, ck: Checker, steps: int, options: dict, command=None) -> None:
    obs, _ = env.reset(seed=[21, 22], options=options)
    ck.after_reset()
    policy = ScriptedPolicy(env)
    policy.reset()
    for _ in range(steps):
        obs, reward, term, _, info = env.step(policy(obs))
        assert not term.any()
        ck.check(reward, term, info, command)


def test_v0_terms_along_the_scripted_walk(rh1_pin) -> None:
    """Rh1Walk-v0 played by the scripted controller (``ScriptedPolicy``) for 60 steps on two gaits: every term and
    the reward against the docstring formulas on Pinocchio's quantities at each step."""
    env = _v0_env(2, reward_weights=WEIGHTS, reward_scales=SCALES)
    ck = Checker(env, rh1_pin, WEIGHTS, SCALES, v1=False)
    _scripted_walk(env, ck, 60, {"gait": GAITS})
    assert ck.stats["progress_nonzero"] >= 100


def test_v1_terms_and_velocity_along_the_scripted_walk(rh1_pin) -> None:
    """Rh1Walk-v1 played by the scripted controller for 50 steps from 1.5–2.5 s into two turning walks: every
    term, the reward and ``info["velocity"]`` against the definitions on Pinocchio's quantities at each step."""
    env = _v1_env(2, reward_weights=WEIGHTS, reward_scales=SCALES, reference_init=(1.5, 2.5))
    ck = Checker(env, rh1_pin, WEIGHTS, SCALES, v1=True)
    _scripted_walk(env, ck, 50, {"command": COMMANDS[:2]}, COMMANDS[:2])
    assert ck.stats["progress_nonzero"] >= 80


def test_default_weights_and_scales_are_the_documented_ones(rh1_pin) -> None:
    """At the default configuration (configs/env.yaml), 25 scripted steps of v0 and of v1 give the terms of the
    docstring tables with their weights and scales (0.05 m, 0.05 m, 0.5 rad, 0.05 m; 0.25 m/s, 0.3 rad/s)."""
    env = _v0_env(2)
    ck = Checker(env, rh1_pin, DOC_WEIGHTS, DOC_SCALES, v1=False)
    _scripted_walk(env, ck, 25, {"gait": GAITS})
    env = _v1_env(2, reference_init=(1.5, 2.5))
    ck = Checker(env, rh1_pin, DOC_WEIGHTS, DOC_SCALES, v1=True)
    _scripted_walk(env, ck, 25, {"command": COMMANDS[:2]}, COMMANDS[:2])


def test_applied_torque_is_the_clipped_pd_law(rh1_pin) -> None:
    """The joint torques the torque and energy terms read (``sim.applied_torque``) are the PD law with the env's
    gains: after one physics substep from the state (q, v), τ = clip(τ_ff + k_p (θ* − θ) − k_d θ̇, ±effort), k_p and
    k_d the leg gains on the hip, knee and ankle joints and the upper-body gains elsewhere (names from Pinocchio's
    model), the efforts Pinocchio's; targets far off saturate some joints."""
    env = _v1_env(2)
    env.reset(seed=[3, 4], options={"command": [0.1, 0.0, 0.0]})
    env.step(np.zeros((2, 21)))  # a state with joint rates
    core, cfg = env.core, env.core.config
    sim = core.sim
    oracle = Oracle(rh1_pin, sim)
    names = [rh1_pin.pmodel.names[int(j)] for j in rh1_pin.body_to_pin_joint[1:]]
    leg = np.array([any(k in n for k in ("hip", "knee", "ankle")) for n in names])
    kp = np.where(leg, cfg.kp_leg, cfg.kp_upper)
    kd = np.where(leg, cfg.kd_leg, cfg.kd_upper)
    rng = np.random.default_rng(9)
    theta, theta_dot = sim.q[:, 7:].copy(), sim.v[:, 6:].copy()
    tau_ff = rng.uniform(-0.3, 0.3, (2, 21)) * oracle.effort
    target = theta + rng.normal(0.0, 0.05, (2, 21))
    target[:, ::4] += rng.choice([-1.0, 1.0], target[:, ::4].shape)  # beyond the effort
    sim.step(tau_ff, 1, target)
    u = tau_ff + kp * (target - theta) - kd * theta_dot
    want = np.clip(u, -oracle.effort, oracle.effort)
    np.testing.assert_allclose(sim.applied_torque, want, rtol=1e-12, atol=1e-9)
    saturated = np.abs(u) > oracle.effort
    assert 5 <= saturated.sum() <= 30  # both branches of the clip were exercised


def test_torque_and_energy_in_torque_mode(rh1_pin) -> None:
    """In ``action_mode="torque"`` the applied torques are effort · a (no PD, no feed-forward): there the torque
    term is −w mean(a²) and the energy term −w Σ |effort a θ̇| dt, checked with the rest of v0's terms."""
    env = _v0_env(2, action_mode="torque", reward_weights=WEIGHTS, reward_scales=SCALES)
    env.reset(seed=[8, 9], options={"gait": GAITS})
    ck = Checker(env, rh1_pin, WEIGHTS, SCALES, v1=False)
    ck.after_reset()
    rng = np.random.default_rng(3)
    for _ in range(5):
        a = rng.uniform(-0.3, 0.3, (2, 21))
        _, reward, term, _, info = env.step(a)
        np.testing.assert_allclose(env.core.sim.applied_torque, a * ck.oracle.effort, rtol=1e-15, atol=0)
        np.testing.assert_allclose(info["reward_torque"], -WEIGHTS["torque"] * np.mean(a**2, axis=1), rtol=1e-12)
        ck.check(reward, term, info)
