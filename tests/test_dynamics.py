"""Inverse dynamics two ways (paper eqs. 5–10 and Lie-group RNEA/CRBA), checked against
Pinocchio, finite differences, the skew-symmetry of Ṁ − 2C and closed-form cases."""

from __future__ import annotations

import numpy as np
import pytest

import dynamics as dyn

from .pin_helpers import pin, random_state, rel_err

N_STATES = 100


def test_all_quantities_match_pinocchio_on_100_random_states(rh1_pin) -> None:
    p = rh1_pin
    model, data = p.model, p.data
    rng = np.random.default_rng(20)
    worst = {"M": 0.0, "g": 0.0, "rnea": 0.0, "nle": 0.0}
    for _ in range(N_STATES):
        q, v, a = random_state(model, rng)
        qp, vp, ap = p.q_to_pin(q), p.v_to_pin(v), p.v_to_pin(a)
        Mp = pin.crba(p.pmodel, p.pdata, qp)
        Mp = p.matrix_from_pin(np.triu(Mp) + np.triu(Mp, 1).T)
        worst["M"] = max(worst["M"], rel_err(dyn.crba(model, data, q), Mp))
        gp = p.v_from_pin(pin.computeGeneralizedGravity(p.pmodel, p.pdata, qp))
        worst["g"] = max(worst["g"], rel_err(dyn.gravity_torques(model, data, q), gp))
        taup = p.v_from_pin(pin.rnea(p.pmodel, p.pdata, qp, vp, ap))
        worst["rnea"] = max(worst["rnea"], rel_err(dyn.rnea(model, data, q, v, a), taup))
        hp = p.v_from_pin(pin.nonLinearEffects(p.pmodel, p.pdata, qp, vp))
        worst["nle"] = max(worst["nle"], rel_err(dyn.nonlinear_effects(model, data, q, v), hp))
    assert max(worst.values()) <= 1e-9, worst


def test_lagrangian_form_matches_pinocchio(rh1_pin) -> None:
    """The paper's eq. 5 and the completed eq. 10 against Pinocchio directly."""
    p = rh1_pin
    rng = np.random.default_rng(21)
    for _ in range(10):
        q, v, a = random_state(p.model, rng)
        qp = p.q_to_pin(q)
        Mp = pin.crba(p.pmodel, p.pdata, qp)
        Mp = p.matrix_from_pin(np.triu(Mp) + np.triu(Mp, 1).T)
        assert rel_err(dyn.lagrangian_mass_matrix(p.model, p.data, q), Mp) <= 1e-9
        taup = p.v_from_pin(pin.rnea(p.pmodel, p.pdata, qp, p.v_to_pin(v), p.v_to_pin(a)))
        assert rel_err(dyn.lagrangian_inverse_dynamics(p.model, p.data, q, v, a), taup) <= 1e-9
        Cp = p.matrix_from_pin(pin.computeCoriolisMatrix(p.pmodel, p.pdata, qp, p.v_to_pin(v)))
        C = dyn.coriolis_matrix(p.model, p.data, q, v)
        # C is not unique, C v is.
        assert rel_err(C @ v, Cp @ v) <= 1e-9


def test_lagrangian_and_recursive_forms_agree(rh1: dyn.Model) -> None:
    data = rh1.create_data()
    rng = np.random.default_rng(22)
    for _ in range(20):
        q, v, a = random_state(rh1, rng)
        M = dyn.crba(rh1, data, q).copy()
        assert rel_err(dyn.lagrangian_mass_matrix(rh1, data, q), M) <= 1e-9
        tau = dyn.rnea(rh1, data, q, v, a).copy()
        assert rel_err(dyn.lagrangian_inverse_dynamics(rh1, data, q, v, a), tau) <= 1e-9
        g = dyn.gravity_torques(rh1, data, q).copy()
        assert rel_err(dyn.potential_gradient(rh1, data, q), g) <= 1e-9
        h = dyn.nonlinear_effects(rh1, data, q, v).copy()
        assert rel_err(dyn.coriolis_matrix(rh1, data, q, v) @ v, h - g) <= 1e-9
        assert rel_err(M @ a + h, tau) <= 1e-12


def test_mass_matrix_is_symmetric_positive_definite(rh1: dyn.Model) -> None:
    data = rh1.create_data()
    rng = np.random.default_rng(23)
    for _ in range(50):
        M = dyn.crba(rh1, data, dyn.random_configuration(rh1, rng))
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0.0


def test_mass_matrix_kinetic_energy_matches_body_twists(rh1: dyn.Model) -> None:
    """½ vᵀ M v = Σ ½ V_iᵀ G_i V_i with V_i from finite differences of the POE poses."""
    data = rh1.create_data()
    rng = np.random.default_rng(24)
    q, v, _ = random_state(rh1, rng)
    eps = 1e-6
    gp = dyn.forward_kinematics(rh1, data, dyn.integrate(rh1, q, v, eps)).copy()
    gm = dyn.forward_kinematics(rh1, data, dyn.integrate(rh1, q, v, -eps)).copy()
    T = 0.0
    for i in range(rh1.nbodies):
        Vb = dyn.lie.log_se3(dyn.lie.inverse(gm[i]) @ gp[i]) / (2 * eps)
        T += 0.5 * Vb @ rh1.spatial_inertia[i] @ Vb
    assert 0.5 * v @ dyn.crba(rh1, data, q) @ v == pytest.approx(T, rel=1e-7)


def test_gravity_is_the_gradient_of_the_potential(rh1: dyn.Model) -> None:
    """N = ∂V/∂q (paper eq. 9) by central differences of V(q) (paper eq. 7)."""
    data = rh1.create_data()
    rng = np.random.default_rng(25)
    q = dyn.random_configuration(rh1, rng)
    eps = 1e-6
    fd = np.zeros(rh1.nv)
    for k in range(rh1.nv):
        e = np.zeros(rh1.nv)
        e[k] = eps
        fd[k] = (dyn.potential_energy(rh1, data, dyn.integrate(rh1, q, e))
                 - dyn.potential_energy(rh1, data, dyn.integrate(rh1, q, -e))) / (2 * eps)
    assert rel_err(dyn.gravity_torques(rh1, data, q), fd) <= 1e-7


def test_mdot_minus_2c_is_skew_symmetric(rh1: dyn.Model) -> None:
    """Ṁ − 2C is skew (passivity); Ṁ by central differences of CRBA along q ⊕ v t."""
    data = rh1.create_data()
    rng = np.random.default_rng(26)
    for _ in range(5):
        q, v, _ = random_state(rh1, rng)
        eps = 1e-6
        Mp = dyn.crba(rh1, data, dyn.integrate(rh1, q, v, eps)).copy()
        Mm = dyn.crba(rh1, data, dyn.integrate(rh1, q, v, -eps)).copy()
        Mdot = (Mp - Mm) / (2 * eps)
        S = Mdot - 2.0 * dyn.coriolis_matrix(rh1, data, q, v)
        assert np.abs(S + S.T).max() <= 1e-6 * np.abs(Mdot).max()
        assert np.abs(S).max() > 1e-3 * np.abs(Mdot).max()  # C is not trivially Ṁ/2


FREE_BODY = """<robot name="brick">
  <link name="brick"><inertial><origin xyz="0 0 0"/><mass value="2.5"/>
    <inertia ixx="0.3" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.1"/></inertial></link>
</robot>"""


def test_free_rigid_body_closed_forms() -> None:
    """A lone body: holding it takes m g upward; rotation obeys Euler's equations."""
    model = dyn.load_model_from_string(FREE_BODY)
    data = model.create_data()
    rng = np.random.default_rng(27)
    q = dyn.random_configuration(model, rng)
    R = dyn.lie.quat_to_rotation(q[3:7])
    tau = dyn.gravity_torques(model, data, q)
    np.testing.assert_allclose(R @ tau[:3], [0.0, 0.0, 2.5 * 9.81], atol=1e-12)
    np.testing.assert_allclose(tau[3:], 0.0, atol=1e-12)
    I = np.diag([0.3, 0.2, 0.1])
    w, dw = rng.normal(size=3), rng.normal(size=3)
    v = np.concatenate([np.zeros(3), w])
    a = np.concatenate([-np.cross(w, np.zeros(3)), dw])
    tau = dyn.rnea(model, data, q, v, a) - dyn.gravity_torques(model, data, q)
    np.testing.assert_allclose(tau[3:], I @ dw + np.cross(w, I @ w), atol=1e-12)
    np.testing.assert_allclose(dyn.crba(model, data, q), np.diag([2.5, 2.5, 2.5, 0.3, 0.2, 0.1]))


PENDULUM = """<robot name="pendulum">
  <link name="pivot"><inertial><mass value="1000"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="bob"><inertial><origin xyz="0 0 -0.8"/><mass value="1.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="hinge" type="revolute"><parent link="pivot"/><child link="bob"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="10"/></joint>
</robot>"""


def test_pendulum_joint_torque_closed_form() -> None:
    """τ = (I + m l²) θ̈ + m g l sin θ for a pendulum on a base held still."""
    model = dyn.load_model_from_string(PENDULUM)
    data = model.create_data()
    m, l, Iyy = 1.5, 0.8, 0.01
    for theta, thdd in ((0.3, 0.0), (-1.1, 2.0), (2.0, -0.5)):
        q = model.neutral_configuration()
        q[7] = theta
        v = np.zeros(model.nv)
        v[6] = 0.7
        a = np.zeros(model.nv)
        a[6] = thdd
        tau = dyn.rnea(model, data, q, v, a)
        assert tau[6] == pytest.approx((Iyy + m * l * l) * thdd + m * 9.81 * l * np.sin(theta), rel=1e-12)


def test_bad_dynamics_inputs_are_named(rh1: dyn.Model) -> None:
    data = rh1.create_data()
    q, v, a = rh1.neutral_configuration(), np.zeros(27), np.zeros(27)
    with pytest.raises(ValueError, match=r"v must have shape \(27,\)"):
        dyn.rnea(rh1, data, q, np.zeros(28), a)
    bad = a.copy()
    bad[3] = np.inf
    with pytest.raises(ValueError, match="a contains NaN or inf"):
        dyn.rnea(rh1, data, q, v, bad)
    with pytest.raises(ValueError, match="v contains NaN"):
        dyn.nonlinear_effects(rh1, data, q, bad)
    with pytest.raises(ValueError, match="q must have shape"):
        dyn.crba(rh1, data, q[:-1])
