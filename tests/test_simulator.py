"""Forward dynamics, contact and integration: ABA against M⁻¹(τ − h) and Pinocchio,
conservation laws, closed forms, convergence orders, determinism and batching."""

from __future__ import annotations

import numpy as np
import pytest

import dynamics as dyn
from dynamics.contact import FloorParams, point_force
from dynamics.model import RH1_URDF

from .pin_helpers import pin, random_state, rel_err

# No floor, no joint stops: the idealised free-floating robot of the conservation laws.
NO_STOPS = {"limit_frequency": 0.0, "limit_damping_ratio": 0.0}
NO_FLOOR = {"contacts": {"frames": [], "bodies": False},
            "simulation": {"dt": 0.001, "integrator": "rk4", **NO_STOPS}}


def test_aba_matches_mass_matrix_solve(rh1: dyn.Model) -> None:
    data = rh1.create_data()
    rng = np.random.default_rng(30)
    for _ in range(50):
        q, v, _ = random_state(rh1, rng)
        tau = rng.normal(scale=20.0, size=rh1.nv)
        fext = rng.normal(scale=10.0, size=(rh1.nbodies, 6))
        a = dyn.aba(rh1, data, q, v, tau, fext).copy()
        M = dyn.crba(rh1, data, q).copy()
        h = dyn.nonlinear_effects(rh1, data, q, v).copy()
        # Σ Jᵢᵀ Fᵢ: body wrenches enter through the body Jacobians (paper eq. 4).
        JtF = sum(dyn.body_jacobian(rh1, data, q, rh1.body_names[i]).T @ fext[i] for i in range(rh1.nbodies))
        assert rel_err(a, np.linalg.solve(M, tau + JtF - h)) <= 1e-9


def test_aba_matches_pinocchio_with_external_forces(rh1_pin) -> None:
    p = rh1_pin
    rng = np.random.default_rng(31)
    for _ in range(50):
        q, v, _ = random_state(p.model, rng)
        tau = rng.normal(scale=20.0, size=p.model.nv)
        fext = rng.normal(scale=10.0, size=(p.model.nbodies, 6))
        forces = [pin.Force.Zero() for _ in range(p.pmodel.njoints)]
        for i, jid in enumerate(p.body_to_pin_joint):
            forces[int(jid)] = pin.Force(fext[i])
        ap = pin.aba(p.pmodel, p.pdata, p.q_to_pin(q), p.v_to_pin(v), p.v_to_pin(tau), forces)
        assert rel_err(dyn.aba(p.model, p.data, q, v, tau, fext), p.v_from_pin(ap)) <= 1e-9


def test_aba_rejects_bad_input(rh1: dyn.Model) -> None:
    data = rh1.create_data()
    q, v = rh1.neutral_configuration(), np.zeros(rh1.nv)
    with pytest.raises(ValueError, match=r"tau must have shape \(27,\)"):
        dyn.aba(rh1, data, q, v, np.zeros(21))
    with pytest.raises(ValueError, match=r"fext must have shape \(22, 6\)"):
        dyn.aba(rh1, data, q, v, np.zeros(27), np.zeros((21, 6)))
    bad = np.zeros(27)
    bad[7] = np.nan
    with pytest.raises(ValueError, match="tau contains NaN"):
        dyn.aba(rh1, data, q, v, bad)


def test_momentum_is_conserved_without_gravity_and_floor() -> None:
    """Zero gravity, no floor, random joint torques for 2 s: P and L constant (RK4, 1 ms)."""
    model = dyn.load_model(RH1_URDF, gravity=(0.0, 0.0, 0.0))
    sim = dyn.Simulator(model, config=NO_FLOOR)
    rng = np.random.default_rng(32)
    q0 = dyn.random_configuration(model, rng, base_range=0.2)
    v0 = rng.normal(scale=0.5, size=model.nv)
    sim.reset(q0, v0)
    P0, L0 = sim.momentum()
    worst_P = worst_L = 0.0
    for _ in range(100):  # 100 × 20 ms
        # 0.2 % of the effort limits, redrawn every 20 ms: joints reach ~18 rad/s.
        sim.step(0.002 * model.effort_limit * rng.normal(size=model.njoints), n_substeps=20)
        P, L = sim.momentum()
        worst_P = max(worst_P, np.linalg.norm(P - P0) / np.linalg.norm(P0))
        worst_L = max(worst_L, np.linalg.norm(L - L0) / np.linalg.norm(L0))
    assert sim.time == pytest.approx(2.0)
    assert worst_P <= 1e-9 and worst_L <= 1e-9, (worst_P, worst_L)


def test_energy_is_conserved_without_damping_or_floor() -> None:
    """Gravity, no floor, no torques, RK4 at 1 ms: total energy drifts ≤ 1e-6 relative over 5 s."""
    model = dyn.rh1_model()
    sim = dyn.Simulator(model, config=NO_FLOOR)
    rng = np.random.default_rng(33)
    sim.reset(dyn.random_configuration(model, rng, base_range=0.2), rng.normal(scale=0.5, size=model.nv))
    E0 = sim.total_energy()
    worst = 0.0
    for _ in range(50):
        sim.step(np.zeros(model.njoints), n_substeps=100)
        worst = max(worst, abs(sim.total_energy() - E0) / abs(E0))
    assert sim.time == pytest.approx(5.0)
    assert worst <= 1e-6, worst


def _free_flight(integrator: str, dt: float, T: float = 0.4) -> np.ndarray:
    model = dyn.rh1_model()
    sim = dyn.Simulator(model, config={**NO_FLOOR, "simulation": {"dt": dt, "integrator": integrator, **NO_STOPS}})
    rng = np.random.default_rng(34)
    sim.reset(dyn.random_configuration(model, rng, base_range=0.2), rng.normal(scale=0.5, size=model.nv))
    tau = 0.005 * model.effort_limit * rng.normal(size=model.njoints)
    sim.step(tau, n_substeps=round(T / dt))
    return np.concatenate([sim.q.copy(), sim.v.copy()])


@pytest.mark.parametrize(("integrator", "order", "dts"), [("euler", 1, (4e-3, 2e-3, 1e-3)),
                                                          ("rk4", 4, (2e-3, 1e-3, 5e-4))])
def test_integrators_converge_with_their_order(integrator: str, order: int, dts: tuple) -> None:
    ref = _free_flight("rk4", 1e-4)
    errs = [np.abs(_free_flight(integrator, dt) - ref).max() for dt in dts]
    rates = [np.log2(errs[k] / errs[k + 1]) for k in range(len(errs) - 1)]
    assert all(abs(r - order) < 0.35 for r in rates), (errs, rates)


def test_standing_robot_settles_on_the_floor() -> None:
    """PD at the home posture: Σ f_z = m g within 0.5 %, ZMP within 2 mm of the COG's projection."""
    sim = dyn.Simulator()
    kp = np.full(sim.model.njoints, 300.0)
    sim.set_pd_gains(kp, 0.05 * kp)
    sim.step(None, n_substeps=3000)
    m_g = sim.model.total_mass * 9.81
    assert sim.contact_force[:, 2].sum() == pytest.approx(m_g, rel=5e-3)
    zmp, com = sim.zmp(), sim.com()
    assert np.linalg.norm(zmp[:2] - com[:2]) <= 2e-3
    assert not sim.batch.non_foot_contact()[0]
    feet = sim.foot_forces()
    assert feet[0, 2] == pytest.approx(feet[1, 2], rel=1e-6)  # symmetric robot, symmetric load


FALL_PENETRATION_BOUND = 0.03  # m; documented in docs/simulator.md


def test_unactuated_robot_falls_and_lies_on_the_floor() -> None:
    """Paper Fig. 6: no torques, 3 s under gravity; no NaN, floor penetration bounded."""
    sim = dyn.Simulator()
    rng = np.random.default_rng(35)
    sim.reset(v=np.concatenate([[0.1, 0.05, 0.0], rng.normal(scale=0.05, size=sim.model.nv - 3)]))
    deepest = 0.0
    for _ in range(150):
        sim.step(None, n_substeps=20)
        assert np.all(np.isfinite(sim.state))
        deepest = max(deepest, -sim.contact_positions()[:, 2].min())
    assert sim.time == pytest.approx(3.0)
    assert sim.q[2] < 0.35  # the pelvis came down
    assert sim.batch.non_foot_contact()[0]  # and something other than the feet is on the floor
    assert deepest <= FALL_PENETRATION_BOUND, deepest


def test_same_inputs_same_numbers_bit_for_bit() -> None:
    def run() -> np.ndarray:
        sim = dyn.Simulator()
        rng = np.random.default_rng(36)
        sim.set_pd_gains(200.0, 10.0)
        for _ in range(20):
            sim.step(rng.normal(scale=3.0, size=21), n_substeps=10, q_target=rng.normal(scale=0.1, size=21))
        return sim.state.copy()

    np.testing.assert_array_equal(run(), run())


def test_batch_gives_the_numbers_of_single_simulators() -> None:
    N = 5
    rng = np.random.default_rng(37)
    taus = rng.normal(scale=5.0, size=(10, N, 21))
    batch = dyn.BatchSimulator(N)
    batch.set_pd_gains(150.0, 5.0)
    q0 = batch.standing_configuration()
    starts = [q0 + np.concatenate([rng.normal(scale=0.01, size=3), np.zeros(4), rng.normal(scale=0.05, size=21)])
              for _ in range(N)]
    batch.reset(np.array(starts))
    for t in range(10):
        assert not batch.step(taus[t], n_substeps=20).any()
    for k in range(N):
        sim = dyn.Simulator()
        sim.set_pd_gains(150.0, 5.0)
        sim.reset(starts[k])
        for t in range(10):
            sim.step(taus[t, k], n_substeps=20)
        np.testing.assert_array_equal(sim.state, batch.states[k])
        np.testing.assert_array_equal(sim.contact_force, batch.contact_force[k])


def test_divergence_is_reported_not_returned_as_nan() -> None:
    sim = dyn.Simulator(integrator="rk4", dt=0.01)
    sim.set_pd_gains(1e9, 0.0)
    target = np.full(21, 0.5)
    with pytest.raises(dyn.SimulationDiverged, match="diverged"):
        for _ in range(100):
            sim.step(None, n_substeps=10, q_target=target)
    assert np.all(np.isfinite(sim.state))
    batch = dyn.BatchSimulator(3, integrator="rk4", dt=0.01)
    batch.set_pd_gains(1e9, 0.0)
    flags = np.zeros(3, dtype=bool)
    for _ in range(100):
        flags |= batch.step(None, 10, q_target=np.full((3, 21), 0.5))
    assert flags.all() and np.all(np.isfinite(batch.states))


def test_torques_are_clamped_at_the_effort_limits() -> None:
    sim = dyn.Simulator()
    sim.step(np.full(21, 1e4), n_substeps=1)
    np.testing.assert_array_equal(sim.applied_torque, sim.model.effort_limit)


def test_push_impulse_changes_momentum_by_force_times_duration() -> None:
    model = dyn.load_model(RH1_URDF, gravity=(0.0, 0.0, 0.0))
    sim = dyn.Simulator(model, config=NO_FLOOR)
    sim.reset(sim.standing_configuration() + np.concatenate([[0, 0, 1.0], np.zeros(25)]))
    P0, _ = sim.momentum()
    sim.push("torso", force=[30.0, -10.0, 5.0], duration=0.05)
    sim.step(None, n_substeps=100)
    P, _ = sim.momentum()
    np.testing.assert_allclose(P - P0, np.array([30.0, -10.0, 5.0]) * 0.05, rtol=1e-9, atol=1e-12)


def test_point_force_laws() -> None:
    paper = FloorParams(model="paper", stiffness=1e5, damping=300.0).packed()
    coulomb = FloorParams(model="coulomb", stiffness=1e5, damping=300.0, friction=0.5,
                          tangential_stiffness=2e4, tangential_damping=100.0).packed()
    # Paper: f = (−K_d v_x, −K_d v_y, −K_f p_z − K_d v_z) below the floor, zero above.
    fx, fy, fz, _ = point_force(paper, 0.0, 0.0, -0.002, 0.1, -0.2, -0.05, 0.0, 0.0, 1.0)
    assert (fx, fy, fz) == pytest.approx((-30.0, 60.0, 200.0 + 15.0))
    assert point_force(paper, 0.0, 0.0, 0.001, 0.0, 0.0, -1.0, 0.0, 0.0, 1.0)[:3] == (0.0, 0.0, 0.0)
    # The floor never pulls: a point leaving fast has f_z clamped to 0 (and no friction).
    assert point_force(paper, 0.0, 0.0, -0.001, 0.0, 0.0, 2.0, 0.0, 0.0, 1.0)[:3] == (0.0, 0.0, 0.0)
    # Coulomb: stick inside the cone, spring to the anchor …
    fx, fy, fz, slip = point_force(coulomb, 0.001, 0.0, -0.001, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    assert (fx, fz, slip) == pytest.approx((-20.0, 100.0, False))
    # … and slip on it: |f_xy| = μ f_z.
    fx, fy, fz, slip = point_force(coulomb, 0.01, 0.01, -0.001, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    assert slip and np.hypot(fx, fy) == pytest.approx(0.5 * fz)


def test_coulomb_floor_holds_a_pushed_robot_where_the_paper_floor_creeps() -> None:
    """A steady horizontal push below the friction limit: the paper's viscous floor lets the
    feet creep (f / K_d), the Coulomb floor holds them."""
    moved = {}
    for model in ("paper", "coulomb"):
        sim = dyn.Simulator(config={"floor": {"model": model}})
        sim.set_pd_gains(300.0, 15.0)
        sim.step(None, n_substeps=500)
        cp = sim.contacts
        left_foot = (cp.foot == 0) & np.isclose(cp.local[:, 2], cp.local[cp.foot == 0, 2].min())  # sole points
        x0 = sim.contact_positions()[left_foot, 0].mean()
        sim.push("pelvis", force=[20.0, 0.0, 0.0], duration=10.0)
        sim.step(None, n_substeps=2000)
        moved[model] = sim.contact_positions()[left_foot, 0].mean() - x0
    assert moved["coulomb"] < 1e-3 < moved["paper"], moved


@pytest.mark.parametrize(
    ("cfg", "message"),
    [
        ({"floor": {"stiffness": -1.0}}, r"floor.stiffness must be > 0"),
        ({"floor": {"stifness": 1.0}}, r"floor: unknown field"),
        ({"floor": {"model": "ice"}}, r"floor.model must be 'coulomb' or 'paper'"),
        ({"floor": {"damping": "soft"}}, r"floor.damping must be a number"),
        ({"simulation": {"dt": 0.0}}, r"simulation.dt must be"),
        ({"simulation": {"integrator": "verlet"}}, r"simulation.integrator must be one of"),
        ({"contacts": {"frames": ["l_toe"]}}, r"contacts.frames: no frame named 'l_toe'"),
        ({"contacts": {"grid": [2]}}, r"contacts.grid must be two integers"),
        ({"physics": {}}, r"unknown section"),
    ],
)
def test_bad_config_names_the_field(cfg: dict, message: str) -> None:
    with pytest.raises(dyn.ConfigError, match=message):
        dyn.Simulator(config=cfg)


def test_broken_yaml_file_is_reported(tmp_path) -> None:
    bad = tmp_path / "sim.yaml"
    bad.write_text("floor: [unclosed\n")
    with pytest.raises(dyn.ConfigError, match="not valid YAML"):
        dyn.Simulator(config=bad)


def test_step_rejects_bad_actions() -> None:
    sim = dyn.Simulator()
    with pytest.raises(ValueError, match=r"tau must have shape \(21,\)"):
        sim.step(np.zeros(20))
    with pytest.raises(ValueError, match="tau contains NaN"):
        sim.step(np.full(21, np.nan))
