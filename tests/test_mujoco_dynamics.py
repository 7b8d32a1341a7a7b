"""Our dynamics against MuJoCo in motion, on the same URDF, through the MuJoCo backend (``rh1_env.mujoco_sim``).

The two simulators use different velocity coordinates for the floating base. Ours (``docs/dynamics.md``) is
the pelvis body twist V = (v_b, ω_b), Murray–Li–Sastry order: v_b = Rᵀ ṗ, ω̂_b = Rᵀ Ṙ (p, R the pelvis
origin and orientation in the world). MuJoCo's free joint has qvel = (ṗ, ω_b): the linear velocity of the
body origin in the WORLD frame, the angular velocity in the BODY frame (its qpos has the quaternion
(w, x, y, z), ours (x, y, z, w)). With the joints permuted to MuJoCo's dof order (the backend's ``_vadr``),

    q̇_mj = J(q) v,   J = diag(R, I₃, Iₙ),   J̇ v = (Ṙ v_b, 0, 0) = (R (ω_b × v_b), 0, 0).

Power is coordinate-free, τ_mjᵀ q̇_mj = τ_oursᵀ v, so generalized forces map by τ_ours = Jᵀ τ_mj; the kinetic
energy ½ q̇_mjᵀ M_mj q̇_mj = ½ vᵀ (Jᵀ M_mj J) v gives M_ours = Jᵀ M_mj J; and MuJoCo's equation of motion
M_mj q̈_mj + b_mj = τ_mj with q̈_mj = J v̇ + J̇ v becomes Jᵀ M_mj J v̇ + Jᵀ (M_mj J̇ v + b_mj) = τ_ours, so our
nonlinear effects (RNEA at v̇ = 0: C(q, v) v + g(q)) must equal

    h_ours(q, v) = Jᵀ (M_mj J̇ v + b_mj),   b_mj = MuJoCo's ``qfrc_bias`` at qvel = J v.

(b_mj itself does not depend on ṗ: a uniform translation changes no force (Galilean invariance); our h
depends on v_b only through the J̇ v term. An unrotated linear velocity in the backend's conversion is caught
by the conversion and trajectory tests, not by the bias test.)

MuJoCo's inertia comes from its own URDF parser (``MjSpec.from_file`` in the backend), its M from ``mj_crb``
(read with ``mj_fullM``), its bias from ``mj_rne``: an implementation independent of ``dynamics/``.
"""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from scipy.spatial.transform import Rotation  # noqa: E402

import dynamics as dyn  # noqa: E402
from dynamics.model import RH1_URDF  # noqa: E402
from rh1_env.mujoco_sim import MujocoBatchSimulator  # noqa: E402

NO_STOPS = {"simulation": {"limit_frequency": 0.0}}  # no joint stops in either simulator (free flight)
H = 5.0e-4  # RK4 step of the trajectory tests, s
T_END = 1.0  # s
CHECKPOINTS = 20  # states compared along the trajectory (every 50 ms)


def _rotation(q: np.ndarray) -> np.ndarray:
    """Pelvis rotation of our q (quaternion x, y, z, w; normalised), by scipy (independent of both simulators)."""
    return Rotation.from_quat(q[3:7]).as_matrix()


def _jacobian(sim: MujocoBatchSimulator, q: np.ndarray) -> np.ndarray:
    """J(q) with q̇_mj = J v (module doc), MuJoCo's dof order."""
    m = sim.model
    J = np.zeros((m.nv, m.nv))
    J[:3, :3] = _rotation(q)
    J[3:6, 3:6] = np.eye(3)
    J[sim._vadr, 6 + np.arange(m.njoints)] = 1.0
    return J


def _jdot_v(q: np.ndarray, v: np.ndarray, nv: int) -> np.ndarray:
    """J̇ v = (R (ω_b × v_b), 0, 0)."""
    out = np.zeros(nv)
    out[:3] = _rotation(q) @ np.cross(v[3:6], v[:3])
    return out


def _random_state(m: dyn.Model, rng: np.random.Generator, speed: float) -> tuple[np.ndarray, np.ndarray]:
    """Random pelvis pose (uniform orientation), joints uniform within their limits, random twist and rates."""
    q = dyn.random_configuration(m, rng, base_range=2.0)
    v = speed * rng.normal(size=m.nv)
    return q, v


def _assert_passive_free(mm) -> None:
    """Nothing of MuJoCo's beyond the rigid bodies may enter M, the bias or the motion."""
    assert np.all(mm.dof_armature == 0.0)  # armature would be added to M
    assert np.all(mm.dof_damping == 0.0) and np.all(mm.dof_frictionloss == 0.0)
    assert np.all(mm.jnt_stiffness == 0.0) and np.all(mm.body_gravcomp == 0.0)


@pytest.fixture(scope="module")
def mj_sim() -> MujocoBatchSimulator:
    """The product's MuJoCo model (default config: its joint limits are rows of the constraint solver only,
    inactive within the limits and never part of M or ``qfrc_bias``)."""
    return MujocoBatchSimulator(1, parallel=False)


def test_free_joint_velocity_conversion_against_finite_differences_and_mujoco_kinematics(mj_sim):
    """The backend's ``_to_mujoco`` (via ``reset_robot``) writes qvel = J(q) v: its linear part equals the
    central finite difference of the pelvis position along ``dynamics.integrate(q, v, ±ε)`` (world frame),
    its angular part vee(Rᵀ Ṙ) from the finite difference of the rotation (body frame), joint rates at
    MuJoCo's dofs. MuJoCo's own kinematics of that qvel (``mj_objectVelocity`` of the ``XBODY``, i.e. the body
    frame, not the inertial one; local orientation; (ω, v) order) gives back our body twist (v_b, ω_b)
    exactly, and ``_from_mujoco`` (the reported ``v``) returns v."""
    s, m, rng = mj_sim, mj_sim.model, np.random.default_rng(11)
    d, eps, res = s._data[0], 1e-6, np.zeros(6)
    pelvis = s._body_mj[0]
    for _ in range(10):
        q, v = _random_state(m, rng, 2.0)
        s.reset_robot(0, q, v)
        qp, qm = dyn.integrate(m, q, v, eps), dyn.integrate(m, q, v, -eps)
        p_dot = (qp[:3] - qm[:3]) / (2 * eps)
        W = _rotation(q).T @ (_rotation(qp) - _rotation(qm)) / (2 * eps)
        omega_body = np.array([W[2, 1], W[0, 2], W[1, 0]])
        np.testing.assert_allclose(d.qvel[:3], p_dot, rtol=0, atol=1e-8 * (1 + np.abs(p_dot).max()))
        np.testing.assert_allclose(d.qvel[3:6], omega_body, rtol=0, atol=1e-8 * (1 + np.abs(omega_body).max()))
        np.testing.assert_array_equal(d.qvel[s._vadr], v[6:])
        np.testing.assert_allclose(d.qvel, _jacobian(s, q) @ v, rtol=0, atol=1e-14 * np.abs(v).max())
        np.testing.assert_allclose(d.qpos[[4, 5, 6, 3]], q[3:7], rtol=0, atol=1e-15)
        mujoco.mj_objectVelocity(s.mjmodel, d, mujoco.mjtObj.mjOBJ_XBODY, pelvis, res, 1)
        np.testing.assert_allclose(np.r_[res[3:], res[:3]], v[:6], rtol=0, atol=1e-13 * np.abs(v).max())
        np.testing.assert_allclose(s.v[0], v, rtol=0, atol=1e-14 * np.abs(v).max())
        np.testing.assert_allclose(s.q[0], q, rtol=0, atol=1e-14 * np.abs(q).max())


def test_mass_matrix_matches_mujoco_at_rotated_moving_states(mj_sim):
    """Our CRBA M(q) equals Jᵀ M_mj J (module doc), M_mj = ``mj_fullM`` after ``mj_forward`` at the state the
    backend wrote, at 20 random states (rotated base, joints within limits): max |ΔM| / ‖M‖_F ≤ 1e-9."""
    s, m, rng = mj_sim, mj_sim.model, np.random.default_rng(3)
    mm, d, data = s.mjmodel, s._data[0], m.create_data()
    _assert_passive_free(mm)
    M_mj, worst = np.zeros((mm.nv, mm.nv)), 0.0
    for _ in range(20):
        q, v = _random_state(m, rng, 2.0)
        s.reset_robot(0, q, v)
        mujoco.mj_forward(mm, d)
        mujoco.mj_fullM(mm, d, M_mj)
        J = _jacobian(s, q)
        M = dyn.crba(m, data, q)
        worst = max(worst, np.abs(M - J.T @ M_mj @ J).max() / np.linalg.norm(M))
    assert worst <= 1e-9, worst


def test_bias_forces_match_mujoco_at_rotated_moving_states(mj_sim):
    """Our RNEA at zero acceleration, C(q, v) v + g(q), equals Jᵀ (M_mj J̇ v + qfrc_bias) (module doc) at 20
    random moving states: ≤ 1e-9 relative to ‖h‖, and its velocity part h(q, v) − h(q, 0) (Coriolis and
    centrifugal alone) ≤ 1e-9 relative to its own norm. The J̇ v term is not negligible there."""
    s, m, rng = mj_sim, mj_sim.model, np.random.default_rng(5)
    mm, d, data = s.mjmodel, s._data[0], m.create_data()
    _assert_passive_free(mm)
    M_mj, worst, worst_cv = np.zeros((mm.nv, mm.nv)), 0.0, 0.0
    zero = np.zeros(m.nv)
    for _ in range(20):
        q, v = _random_state(m, rng, 3.0)
        s.reset_robot(0, q, np.zeros(m.nv))
        g_mj = _jacobian(s, q).T @ d.qfrc_bias
        s.reset_robot(0, q, v)
        mujoco.mj_forward(mm, d)
        mujoco.mj_fullM(mm, d, M_mj)
        J = _jacobian(s, q)
        jdot_term = J.T @ M_mj @ _jdot_v(q, v, m.nv)
        h_mj = jdot_term + J.T @ d.qfrc_bias
        h = dyn.nonlinear_effects(m, data, q, v).copy()
        cv = h - dyn.nonlinear_effects(m, data, q, zero)
        assert np.linalg.norm(jdot_term) > 0.01 * np.linalg.norm(h)
        worst = max(worst, np.abs(h - h_mj).max() / np.linalg.norm(h))
        worst_cv = max(worst_cv, np.abs(cv - (h_mj - g_mj)).max() / np.linalg.norm(cv))
    assert worst <= 1e-9, worst
    assert worst_cv <= 1e-9, worst_cv


def _flight(sim, q0: np.ndarray, v0: np.ndarray, tau: np.ndarray, on_checkpoint=None) -> np.ndarray:
    """(CHECKPOINTS, nq + nv) states of a free flight through the public step API, PD off, torque ``tau``."""
    m = sim.model
    sim.set_pd_gains(0.0, 0.0)
    sim.reset_robot(0, q0, v0)
    k = round(T_END / CHECKPOINTS / sim.dt)
    out = []
    for _ in range(CHECKPOINTS):
        assert not sim.step(tau, k).any()
        assert not sim.in_contact()[0]
        out.append(sim.states[0, : m.nq + m.nv].copy())
        if on_checkpoint is not None:
            on_checkpoint(sim)
    return np.array(out)


def _state_error(a: np.ndarray, b: np.ndarray, nq: int) -> dict[str, float]:
    """Max differences of pelvis position, orientation (quaternion up to sign), joints, velocities."""
    sign = np.sign(np.sum(a[:, 3:7] * b[:, 3:7], axis=1))[:, None]
    return {
        "position": float(np.abs(a[:, :3] - b[:, :3]).max()),
        "orientation": float(np.abs(a[:, 3:7] - sign * b[:, 3:7]).max()),
        "joints": float(np.abs(a[:, 7:nq] - b[:, 7:nq]).max()),
        "velocity": float(np.abs(a[:, nq:] - b[:, nq:]).max()),
    }


def _momentum(m: dyn.Model, data, state: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """World linear momentum P, angular momentum about the world origin L_o and about the COG L_c, kinetic
    energy, from our CRBA (checked against MuJoCo above): M[0:6] v is the whole robot's momentum (P_b, L_b)
    in the pelvis frame about its origin (∂T/∂V_b); P = R P_b, L_o = R L_b + p × P, L_c = L_o − c × P."""
    q, v = state[: m.nq], state[m.nq :]
    M = dyn.crba(m, data, q)
    hb = M[:6] @ v
    R, p = _rotation(q), q[:3]
    P = R @ hb[:3]
    L_o = R @ hb[3:] + np.cross(p, P)
    c = dyn.center_of_mass(m, data, q)
    return P, L_o, L_o - np.cross(c, P), float(0.5 * v @ M @ v)


def _flights(gravity: bool, torque: bool) -> dict[str, np.ndarray]:
    model = dyn.rh1_model() if gravity else dyn.load_model(RH1_URDF, gravity=(0.0, 0.0, 0.0))
    rng = np.random.default_rng(21)
    q0 = dyn.random_configuration(model, rng)
    q0[:3] = [0.3, -0.2, 100.0]  # the floor 100 m below: no contact in 1 s
    v0 = np.r_[0.5 * rng.normal(size=3), rng.normal(size=3), 0.5 * rng.normal(size=model.njoints)]
    inertia = np.diag(dyn.crba(model, model.create_data(), model.neutral_configuration()))[6:]
    tau = inertia * rng.uniform(-0.5, 0.5, model.njoints) if torque else np.zeros(model.njoints)
    mj = MujocoBatchSimulator(1, model, config=NO_STOPS, dt=H, parallel=False)
    _assert_passive_free(mj.mjmodel)
    assert not np.any(mj.mjmodel.jnt_limited)
    mj.mjmodel.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    res = np.zeros(6)
    raw = []

    def mujoco_side(sim):
        """MuJoCo's own state (qpos, and the pelvis body twist by ``mj_objectVelocity``), not the backend's
        conversion of it: the oracle of ``_from_mujoco``."""
        d = sim._data[0]
        mujoco.mj_objectVelocity(sim.mjmodel, d, mujoco.mjtObj.mjOBJ_XBODY, sim._body_mj[0], res, 1)
        raw.append(np.r_[d.qpos[:3], d.qpos[[4, 5, 6, 3]], d.qpos[sim._qadr], res[3:], res[:3], d.qvel[sim._vadr]])

    out = {
        "model": model,
        "tau": tau,
        "ours": _flight(dyn.BatchSimulator(1, model, config=NO_STOPS, dt=H, integrator="rk4"), q0, v0, tau),
        "mujoco": _flight(mj, q0, v0, tau, mujoco_side),
        "reference": _flight(dyn.BatchSimulator(1, model, config=NO_STOPS, dt=H / 2, integrator="rk4"), q0, v0, tau),
        "start": np.r_[q0, v0],
    }
    out["mujoco_raw"] = np.array(raw)
    return out


@pytest.fixture(scope="module", params=[(True, True), (False, False)], ids=["gravity+torque", "no_gravity"])
def flights(request) -> dict[str, np.ndarray]:
    return _flights(*request.param)


def test_spinning_floating_robot_follows_mujoco_for_one_second(flights):
    """A rotated, spinning, free-floating robot (no floor contact, no joint stops, PD off; with gravity and a
    constant joint torque, and without either), 1 s of RK4 at h = 0.5 ms on both simulators (ours: RKMK on
    SE(3), MuJoCo: ``mjINT_RK4`` set on the backend's model), compared every 50 ms: pelvis position,
    orientation, joint angles and all velocities agree to 1e-9 (m, rad, m/s, rad/s; measured ≈ 1e-12). Both
    are also within 1e-8 of our RK4 at h/2 (measured ≈ 7e-10: converged), so the agreement is between two
    accurate solutions of the dynamics, not two identical discretizations. The backend's reported states
    (``_from_mujoco``) equal MuJoCo's raw qpos and its own pelvis body twist (``mj_objectVelocity``)
    at every checkpoint."""
    nq = flights["model"].nq
    err = _state_error(flights["ours"], flights["mujoco"], nq)
    assert max(err.values()) <= 1e-9, ("ours vs mujoco", err)
    for name in ("ours", "mujoco"):
        err = _state_error(flights[name], flights["reference"], nq)
        assert max(err.values()) <= 1e-8, (f"{name} vs reference", err)
    np.testing.assert_allclose(flights["mujoco"], flights["mujoco_raw"], rtol=0, atol=1e-12)
    assert np.abs(flights["ours"][:, nq + 3 : nq + 6]).max() > 0.5  # it spins
    assert np.abs(flights["ours"][:, nq + 6 :]).max() > 1.0  # and its limbs swing


def test_spinning_floating_robot_conserves_momentum(flights):
    """Conservation laws along our trajectory (an oracle independent of both integrators): with gravity, the
    world linear momentum grows by m g t and the angular momentum about the COG stays constant (joint torques
    are internal); without gravity or torques, linear momentum, angular momentum about the world origin and
    the kinetic energy stay constant. Momentum from our CRBA (verified against MuJoCo); tolerances relative
    to the initial magnitudes, 1e-10 (measured ≤ 6e-12)."""
    m, data = flights["model"], flights["model"].create_data()
    P0, Lo0, Lc0, T0 = _momentum(m, data, flights["start"])
    times = T_END / CHECKPOINTS * np.arange(1, CHECKPOINTS + 1)
    scale_p = np.linalg.norm(P0) + m.total_mass * np.linalg.norm(m.gravity) * T_END
    for t, state in zip(times, flights["ours"], strict=True):
        P, Lo, Lc, T = _momentum(m, data, state)
        assert np.linalg.norm(P - P0 - m.total_mass * m.gravity * t) <= 1e-10 * scale_p
        assert np.linalg.norm(Lc - Lc0) <= 1e-10 * np.linalg.norm(Lc0)
        if not np.any(m.gravity) and not np.any(flights["tau"]):
            assert np.linalg.norm(Lo - Lo0) <= 1e-10 * np.linalg.norm(Lo0)
            assert abs(T - T0) <= 1e-10 * T0
