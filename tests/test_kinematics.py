"""POE kinematics, Jacobians and COG against Pinocchio and finite differences."""

from __future__ import annotations

import numpy as np
import pytest

import dynamics as dyn
from dynamics import lie

from .pin_helpers import pin, random_state, rel_err

N_STATES = 100


def test_link_poses_and_cog_match_pinocchio(rh1_pin) -> None:
    p = rh1_pin
    model, data = p.model, p.data
    rng = np.random.default_rng(10)
    worst = 0.0
    frames = [(model.frame_id(n), p.pmodel.getFrameId(n)) for n in model.frame_names]
    for _ in range(N_STATES):
        q, _, _ = random_state(model, rng)
        qp = p.q_to_pin(q)
        pin.forwardKinematics(p.pmodel, p.pdata, qp)
        pin.updateFramePlacements(p.pmodel, p.pdata)
        dyn.forward_kinematics(model, data, q)
        for i, jid in enumerate(p.body_to_pin_joint):
            worst = max(worst, rel_err(data.oMi[i], p.pdata.oMi[int(jid)].homogeneous))
        for ours, theirs in frames:
            worst = max(worst, rel_err(data.oMf[ours], p.pdata.oMf[theirs].homogeneous))
        com = dyn.center_of_mass(model, data, q)
        worst = max(worst, rel_err(com, pin.centerOfMass(p.pmodel, p.pdata, qp)))
    assert worst <= 1e-9, worst


def test_cog_jacobian_matches_pinocchio(rh1_pin) -> None:
    p = rh1_pin
    rng = np.random.default_rng(11)
    for _ in range(20):
        q, _, _ = random_state(p.model, rng)
        J = dyn.jacobian_center_of_mass(p.model, p.data, q)
        Jp = pin.jacobianCenterOfMass(p.pmodel, p.pdata, p.q_to_pin(q))
        assert rel_err(J, np.asarray(Jp)[:, p.perm_v]) <= 1e-9


def test_body_jacobian_matches_pinocchio_local_frame_jacobian(rh1_pin) -> None:
    p = rh1_pin
    rng = np.random.default_rng(12)
    for _ in range(20):
        q, _, _ = random_state(p.model, rng)
        qp = p.q_to_pin(q)
        pin.computeJointJacobians(p.pmodel, p.pdata, qp)
        pin.updateFramePlacements(p.pmodel, p.pdata)
        for name in ("l_sole", "r_hand", "head", "pelvis"):
            Jb = dyn.body_jacobian(p.model, p.data, q, name)
            Jp = pin.getFrameJacobian(p.pmodel, p.pdata, p.pmodel.getFrameId(name), pin.LOCAL)
            assert rel_err(Jb, np.asarray(Jp)[:, p.perm_v]) <= 1e-9, name


def test_world_aligned_frame_jacobian_matches_pinocchio(rh1_pin) -> None:
    p = rh1_pin
    rng = np.random.default_rng(16)
    for _ in range(20):
        q, _, _ = random_state(p.model, rng)
        qp = p.q_to_pin(q)
        pin.computeJointJacobians(p.pmodel, p.pdata, qp)
        pin.updateFramePlacements(p.pmodel, p.pdata)
        for name in ("l_sole", "r_sole", "head"):
            J = dyn.frame_jacobian(p.model, p.data, q, name)
            Jp = pin.getFrameJacobian(p.pmodel, p.pdata, p.pmodel.getFrameId(name), pin.LOCAL_WORLD_ALIGNED)
            assert rel_err(J, np.asarray(Jp)[:, p.perm_v]) <= 1e-9, name


def _twist_fd(model, data, q, frame, eps=1e-6):
    """Central differences of the frame pose along every tangent direction of q.

    Column k is the body twist log(g(q ⊖ ε e_k)⁻¹ g(q ⊕ ε e_k)) / 2ε, independent of
    any Jacobian code.
    """
    cols = []
    for k in range(model.nv):
        e = np.zeros(model.nv)
        e[k] = eps
        gp = dyn.frame_pose(model, data, dyn.integrate(model, q, e), frame)
        gm = dyn.frame_pose(model, data, dyn.integrate(model, q, -e), frame)
        cols.append(lie.log_se3(lie.inverse(gm) @ gp) / (2 * eps))
    return np.array(cols).T


@pytest.mark.parametrize("frame", ["l_sole", "r_hand_tip", "head", "torso", "pelvis"])
def test_jacobians_match_finite_differences(rh1: dyn.Model, frame: str) -> None:
    data = rh1.create_data()
    rng = np.random.default_rng(13)
    for _ in range(3):
        q = dyn.random_configuration(rh1, rng)
        Jb_fd = _twist_fd(rh1, data, q, frame)
        Jb = dyn.body_jacobian(rh1, data, q, frame)
        assert rel_err(Jb, Jb_fd) <= 1e-6
        g = dyn.frame_pose(rh1, data, q, frame)
        Js = dyn.spatial_jacobian(rh1, data, q, frame)
        assert rel_err(Js, lie.adjoint(g) @ Jb_fd) <= 1e-6


def test_cog_jacobian_matches_finite_differences(rh1: dyn.Model) -> None:
    data = rh1.create_data()
    rng = np.random.default_rng(14)
    q = dyn.random_configuration(rh1, rng)
    eps = 1e-6
    fd = np.zeros((3, rh1.nv))
    for k in range(rh1.nv):
        e = np.zeros(rh1.nv)
        e[k] = eps
        cp = dyn.center_of_mass(rh1, data, dyn.integrate(rh1, q, e)).copy()
        cm = dyn.center_of_mass(rh1, data, dyn.integrate(rh1, q, -e)).copy()
        fd[:, k] = (cp - cm) / (2 * eps)
    assert rel_err(dyn.jacobian_center_of_mass(rh1, data, q), fd) <= 1e-6


def test_integrate_and_difference_match_pinocchio(rh1_pin) -> None:
    p = rh1_pin
    rng = np.random.default_rng(15)
    for _ in range(10):
        q, v, _ = random_state(p.model, rng)
        q1 = dyn.integrate(p.model, q, v, 0.3)
        q1p = pin.integrate(p.pmodel, p.q_to_pin(q), p.v_to_pin(v) * 0.3)
        # the quaternion is defined up to sign
        q1p = np.asarray(q1p)[p.perm_q]
        if np.dot(q1[3:7], q1p[3:7]) < 0:
            q1p[3:7] *= -1
        np.testing.assert_allclose(q1, q1p, atol=1e-12)
        np.testing.assert_allclose(dyn.difference(p.model, q, q1), 0.3 * v, atol=1e-10)


def test_home_configuration_stands_on_the_soles(rh1: dyn.Model) -> None:
    """At home the soles are level, side by side, 0.72 m below the pelvis origin."""
    data = rh1.create_data()
    q = rh1.neutral_configuration()
    dyn.forward_kinematics(rh1, data, q)
    for name, side in (("l_sole", 1.0), ("r_sole", -1.0)):
        g = data.oMf[rh1.frame_id(name)]
        np.testing.assert_allclose(g[:3, :3], np.eye(3), atol=1e-15)
        assert g[2, 3] == pytest.approx(-0.72, abs=1e-12)
        assert side * g[1, 3] > 0.05
    com = dyn.center_of_mass(rh1, data, q)
    assert -0.72 < com[2] < 0.0


def test_bad_inputs_are_named(rh1: dyn.Model) -> None:
    data = rh1.create_data()
    with pytest.raises(ValueError, match=r"q must have shape \(28,\)"):
        dyn.forward_kinematics(rh1, data, np.zeros(27))
    q = rh1.neutral_configuration()
    q[9] = np.nan
    with pytest.raises(ValueError, match="q contains NaN"):
        dyn.center_of_mass(rh1, data, q)
