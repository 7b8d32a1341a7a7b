"""URDF loading: the Rh-1 model's shape, generality on random trees, and clear errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import dynamics as dyn
from dynamics.model import RH1_URDF, URDFError

from .pin_helpers import make_pin_pair, pin
from .urdf_factory import random_tree_urdf

RH1_JOINTS = {
    "waist_yaw",
    *(f"{s}_{j}" for s in "lr" for j in ("shoulder_pitch", "shoulder_roll", "elbow_pitch", "wrist_roll")),
    *(
        f"{s}_{j}"
        for s in "lr"
        for j in ("hip_yaw", "hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll")
    ),
}


def test_rh1_has_pinocchio_free_flyer_dimensions(rh1: dyn.Model) -> None:
    assert rh1.nq == 28 and rh1.nv == 27
    assert set(rh1.joint_names) == RH1_JOINTS and len(rh1.joint_names) == 21
    assert rh1.body_names[0] == "pelvis"
    assert rh1.total_mass == pytest.approx(50.0, rel=0.01)
    for name in ("l_sole", "r_sole", "head", "pelvis"):
        rh1.frame_id(name)
    q = rh1.neutral_configuration()
    assert q.shape == (28,) and q[6] == 1.0


def test_rh1_matches_pinocchio_mass_and_joint_limits(rh1_pin) -> None:
    model, pm = rh1_pin.model, rh1_pin.pmodel
    assert model.total_mass == pytest.approx(pin.computeTotalMass(pm), rel=1e-12)
    lo = np.asarray(pm.lowerPositionLimit)[rh1_pin.perm_q[7:]]
    hi = np.asarray(pm.upperPositionLimit)[rh1_pin.perm_q[7:]]
    np.testing.assert_array_equal(model.q_lower, lo)
    np.testing.assert_array_equal(model.q_upper, hi)
    np.testing.assert_array_equal(model.effort_limit, np.asarray(pm.effortLimit)[rh1_pin.perm_v[6:]])
    np.testing.assert_array_equal(model.velocity_limit, np.asarray(pm.velocityLimit)[rh1_pin.perm_v[6:]])


def test_body_inertias_are_physical(rh1: dyn.Model) -> None:
    for i in range(rh1.nbodies):
        G = rh1.spatial_inertia[i]
        np.testing.assert_allclose(G, G.T, atol=1e-15)
        assert np.linalg.eigvalsh(G).min() > 0.0, rh1.body_names[i]
        Ix, Iy, Iz = rh1.principal_inertia[i]
        assert Ix + Iy >= Iz and Iy + Iz >= Ix and Ix + Iz >= Iy
        # The principal COG frame diagonalises the inertia (paper eq. 3).
        R = rh1.cog_placement[i, :3, :3]
        np.testing.assert_allclose(R.T @ rh1.inertia_com[i] @ R, np.diag(rh1.principal_inertia[i]), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)


def test_screw_model_is_consistent(rh1: dyn.Model) -> None:
    """ξ_i = Ad_{g_i(0)} A_i: the spatial twists at home are the body axes moved by the home frames."""
    for i in range(1, rh1.nbodies):
        from dynamics import lie

        np.testing.assert_allclose(rh1.twist_home[i], lie.adjoint(rh1.home_pose[i]) @ rh1.axis_body[i], atol=1e-15)
        # A revolute twist (−ω × q, ω) has its axis through the joint origin q.
        w, v = rh1.twist_home[i, 3:], rh1.twist_home[i, :3]
        np.testing.assert_allclose(v, -np.cross(w, rh1.home_pose[i, :3, 3]), atol=1e-15)


def test_model_is_frozen(rh1: dyn.Model) -> None:
    """The model's arrays are read-only (numpy's own refusal) and its fields cannot be reassigned (a frozen
    dataclass), so a simulator sharing it cannot be changed behind its back."""
    with pytest.raises(ValueError, match=r"^assignment destination is read-only$"):
        rh1.body_kin[0, 0] = 1.0
    with pytest.raises(ValueError, match=r"^assignment destination is read-only$"):
        rh1.mass[0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError, match=r"^cannot assign to field 'name'$"):
        rh1.name = "other"  # type: ignore[misc]


def test_geometry_includes_sole_boxes(rh1: dyn.Model) -> None:
    soles = [g for g in rh1.geometries if g.role == "collision" and g.link in ("l_foot", "r_foot")]
    assert len(soles) == 2
    for g in soles:
        assert g.kind == "box"
        assert g.size[0] == pytest.approx(0.22, abs=0.02) and g.size[1] == pytest.approx(0.13, abs=0.02)
    assert all(g.rgba is None or len(g.rgba) == 4 for g in rh1.geometries)


@pytest.mark.parametrize("seed", range(6))
def test_random_trees_load_like_pinocchio(seed: int) -> None:
    """The loader is general: random trees with unaligned axes, prismatic and fixed joints."""
    rng = np.random.default_rng(100 + seed)
    text = random_tree_urdf(rng, n_links=10)
    model = dyn.load_model_from_string(text)
    pair = make_pin_pair(model, text)
    assert model.total_mass == pytest.approx(pin.computeTotalMass(pair.pmodel), rel=1e-12)
    data = model.create_data()
    for _ in range(5):
        q = dyn.random_configuration(model, rng)
        qp = pair.q_to_pin(q)
        M = dyn.crba(model, data, q)
        Mp = pin.crba(pair.pmodel, pair.pdata, qp)
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        np.testing.assert_allclose(M, pair.matrix_from_pin(Mp), atol=1e-10 * np.abs(Mp).max())
        v, a = rng.normal(size=model.nv), rng.normal(size=model.nv)
        tau = dyn.rnea(model, data, q, v, a)
        taup = pair.v_from_pin(pin.rnea(pair.pmodel, pair.pdata, qp, pair.v_to_pin(v), pair.v_to_pin(a)))
        np.testing.assert_allclose(tau, taup, atol=1e-10 * np.abs(taup).max())


def test_continuous_joint_has_no_position_limits() -> None:
    text = random_tree_urdf(np.random.default_rng(7), n_links=3, prismatic=False, fixed=False)
    text = text.replace('name="joint2" type="revolute"', 'name="joint2" type="continuous"')
    model = dyn.load_model_from_string(text)
    k = model.joint_id("joint2")
    assert model.q_lower[k] == -np.inf and model.q_upper[k] == np.inf
    assert model.nq == 7 + 2


def test_massless_leaf_and_fixed_joints_merge_into_frames() -> None:
    text = random_tree_urdf(np.random.default_rng(8), n_links=8, massless_leaf=True)
    model = dyn.load_model_from_string(text)
    assert set(model.frame_names) == {f"link{k}" for k in range(8)}
    fixed = text.count('type="fixed"')
    assert model.nbodies == 8 - fixed


UNIT = '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'
GOOD = f"""<robot name="r">
  <link name="base">{UNIT.replace('value="1"', 'value="1.0"')}</link>
  <link name="arm">{UNIT}</link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ('<robot name="r">', '<robot name="r"', "not well-formed XML"),
        ('<parent link="base"/>', '<parent link="nowhere"/>', "joint 'shoulder'.*'nowhere'"),
        ('<parent link="base"/>', "", r"joint 'shoulder': missing <parent"),
        ('<axis xyz="0 0 1"/>', '<axis xyz="0 1"/>', r"joint 'shoulder' <axis xyz>"),
        ('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>', r"joint 'shoulder' <axis xyz>: zero axis"),
        ('<mass value="1.0"/>', '<mass value="-1"/>', r"link 'base' <inertial> <mass>: negative"),
        ('<mass value="1.0"/>', '<mass value="heavy"/>', r"link 'base' <inertial> <mass>.*not a number"),
        ('ixx="1" ixy="0"', 'ixx="-5" ixy="0"', r"link 'base' <inertial> <inertia>.*positive"),
        ('<limit lower="-1" upper="1" effort="1" velocity="1"/>', "", r"joint 'shoulder'.*missing <limit>"),
        ('upper="1"', 'upper="-2"', r"joint 'shoulder' <limit>: upper"),
        ('type="revolute"', 'type="floating"', r"joint 'shoulder': unsupported type 'floating'"),
        ('<child link="arm"/>', '<child link="base"/>', r"joint 'shoulder': parent and child are the same"),
        ('<link name="arm">', '<link name="base">', r"link 'base' is defined twice"),
    ],
)
def test_malformed_urdf_errors_name_the_element(old: str, new: str, message: str) -> None:
    assert old in GOOD
    with pytest.raises(URDFError, match=message):
        dyn.load_model_from_string(GOOD.replace(old, new, 1))


def test_good_fixture_loads_and_missing_file_is_reported(tmp_path) -> None:
    assert dyn.load_model_from_string(GOOD).nv == 7
    with pytest.raises(URDFError, match="cannot read URDF"):
        dyn.load_model(tmp_path / "missing.urdf")
    with pytest.raises(ValueError, match="gravity"):
        dyn.load_model(RH1_URDF, gravity=(0.0, np.nan, -9.81))


def test_unknown_names_raise_key_errors(rh1: dyn.Model) -> None:
    with pytest.raises(KeyError, match="no frame named 'l_toe'"):
        rh1.frame_id("l_toe")
    with pytest.raises(KeyError, match="no joint named"):
        rh1.joint_id("neck_pitch")
