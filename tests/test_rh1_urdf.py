"""Independent checks of configs/rh1.urdf.

The file is read with xml.etree.ElementTree and numpy only (not with the
project's loader); the last test additionally loads it with Pinocchio.
"""

from __future__ import annotations

import math
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pytest

URDF_PATH = pathlib.Path(__file__).resolve().parents[1] / "configs" / "rh1.urdf"

ARM_JOINTS = ["shoulder_pitch", "shoulder_roll", "elbow_pitch", "wrist_roll"]
LEG_JOINTS = ["hip_yaw", "hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll"]
EXPECTED_JOINTS = (
    ["waist_yaw"]
    + [f"l_{j}" for j in ARM_JOINTS]
    + [f"r_{j}" for j in ARM_JOINTS]
    + [f"l_{j}" for j in LEG_JOINTS]
    + [f"r_{j}" for j in LEG_JOINTS]
)
EXPECTED_AXES = {"yaw": (0.0, 0.0, 1.0), "pitch": (0.0, 1.0, 0.0), "roll": (1.0, 0.0, 0.0)}

TOTAL_MASS = 50.0
HEIGHT = 1.35
PELVIS_HEIGHT = 0.72


# --------------------------------------------------------------------------- helpers
def _floats(text: str | None, default: str = "0 0 0") -> np.ndarray:
    return np.array([float(v) for v in (text or default).split()], dtype=float)


def rpy_to_matrix(rpy: np.ndarray) -> np.ndarray:
    """URDF fixed-axis roll-pitch-yaw: R = Rz(yaw) @ Ry(pitch) @ Rx(roll)."""
    r, p, y = rpy
    cr, sr = math.cos(r), math.sin(r)
    cp, sp = math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def origin_transform(elem: ET.Element | None) -> np.ndarray:
    """4x4 homogeneous transform of an <origin> element (identity if absent)."""
    t = np.eye(4)
    if elem is None:
        return t
    t[:3, :3] = rpy_to_matrix(_floats(elem.get("rpy")))
    t[:3, 3] = _floats(elem.get("xyz"))
    return t


def inertia_matrix(elem: ET.Element) -> np.ndarray:
    g = {k: float(elem.get(k, "0")) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    return np.array(
        [
            [g["ixx"], g["ixy"], g["ixz"]],
            [g["ixy"], g["iyy"], g["iyz"]],
            [g["ixz"], g["iyz"], g["izz"]],
        ]
    )


def geometry_z_extent(geom: ET.Element, pose: np.ndarray) -> tuple[float, float]:
    """(min z, max z) in the world frame of one <geometry> placed at `pose`."""
    shape = next(iter(geom))
    rot, pos = pose[:3, :3], pose[:3, 3]
    if shape.tag == "box":
        half = _floats(shape.get("size")) / 2.0
        corners = (
            np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
        )
        z = (corners @ rot.T + pos)[:, 2]
        return float(z.min()), float(z.max())
    if shape.tag == "sphere":
        r = float(shape.get("radius"))
        return float(pos[2] - r), float(pos[2] + r)
    if shape.tag == "cylinder":
        r, length = float(shape.get("radius")), float(shape.get("length"))
        az = abs(rot[2, 2])  # z component of the cylinder axis in the world
        half = az * length / 2.0 + r * math.sqrt(max(0.0, 1.0 - az * az))
        return float(pos[2] - half), float(pos[2] + half)
    raise AssertionError(f"unexpected geometry <{shape.tag}>")


# --------------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def robot() -> ET.Element:
    assert URDF_PATH.is_file(), URDF_PATH
    root = ET.parse(URDF_PATH).getroot()
    assert root.tag == "robot"
    return root


@pytest.fixture(scope="module")
def links(robot: ET.Element) -> dict[str, ET.Element]:
    return {link.get("name"): link for link in robot.findall("link")}


@pytest.fixture(scope="module")
def joints(robot: ET.Element) -> dict[str, ET.Element]:
    return {joint.get("name"): joint for joint in robot.findall("joint")}


@pytest.fixture(scope="module")
def home_poses(
    links: dict[str, ET.Element], joints: dict[str, ET.Element]
) -> dict[str, np.ndarray]:
    """World pose of every link frame at the home pose, pelvis at PELVIS_HEIGHT."""
    children: dict[str, list[ET.Element]] = {}
    for joint in joints.values():
        children.setdefault(joint.find("parent").get("link"), []).append(joint)
    base = np.eye(4)
    base[2, 3] = PELVIS_HEIGHT
    poses = {"pelvis": base}
    stack = ["pelvis"]
    while stack:
        parent = stack.pop()
        for joint in children.get(parent, []):
            child = joint.find("child").get("link")
            poses[child] = poses[parent] @ origin_transform(joint.find("origin"))
            stack.append(child)
    assert set(poses) == set(links)
    return poses


def total_mass(links: dict[str, ET.Element]) -> float:
    """Sum of all <inertial><mass> values."""
    return sum(
        float(m.get("value"))
        for m in (lk.find("inertial/mass") for lk in links.values())
        if m is not None
    )


def _sole_box(
    links: dict[str, ET.Element], joints: dict[str, ET.Element], side: str
) -> tuple[str, ET.Element]:
    """(foot link name, its collision <box>) for the foot carrying the `side` sole frame."""
    sole_joint = next(j for j in joints.values() if j.find("child").get("link") == f"{side}_sole")
    foot = sole_joint.find("parent").get("link")
    boxes = links[foot].findall("collision/geometry/box")
    assert len(boxes) == 1, f"{foot} needs exactly one collision box"
    return foot, boxes[0]


# --------------------------------------------------------------------------- tests
def test_robot_name(robot: ET.Element) -> None:
    assert robot.get("name") == "rh1"


def test_tree_rooted_at_pelvis(links: dict[str, ET.Element], joints: dict[str, ET.Element]) -> None:
    child_links = [j.find("child").get("link") for j in joints.values()]
    assert len(child_links) == len(set(child_links)), "a link has two parents"
    roots = set(links) - set(child_links)
    assert roots == {"pelvis"}
    for joint in joints.values():
        assert joint.find("parent").get("link") in links
        assert joint.find("child").get("link") in links


def test_joint_names_types_and_order(robot: ET.Element) -> None:
    movable = [j for j in robot.findall("joint") if j.get("type") != "fixed"]
    assert [j.get("name") for j in movable] == EXPECTED_JOINTS
    assert all(j.get("type") == "revolute" for j in movable)


def test_fixed_frames(links: dict[str, ET.Element], joints: dict[str, ET.Element]) -> None:
    fixed_children = {
        j.find("child").get("link") for j in joints.values() if j.get("type") == "fixed"
    }
    assert {"head", "l_sole", "r_sole"} <= fixed_children
    assert links["head"].find("inertial") is not None
    for side in ("l", "r"):
        assert links[f"{side}_sole"].find("inertial") is None


@pytest.mark.parametrize("name", EXPECTED_JOINTS)
def test_joint_axis_and_limits(joints: dict[str, ET.Element], name: str) -> None:
    joint = joints[name]
    kind = name.rsplit("_", 1)[1]
    axis = _floats(joint.find("axis").get("xyz"))
    np.testing.assert_allclose(axis, EXPECTED_AXES[kind])
    np.testing.assert_allclose(_floats(joint.find("origin").get("rpy")), 0.0)
    limit = joint.find("limit")
    assert limit is not None
    lower, upper = float(limit.get("lower")), float(limit.get("upper"))
    effort, velocity = float(limit.get("effort")), float(limit.get("velocity"))
    assert lower < upper
    assert lower <= 0.0 <= upper, "home pose must be inside the limits"
    assert effort > 0.0
    assert velocity > 0.0


def test_total_mass(links: dict[str, ET.Element]) -> None:
    for name, link in links.items():
        mass = link.find("inertial/mass")
        assert mass is None or float(mass.get("value")) > 0.0, name
    assert total_mass(links) == pytest.approx(TOTAL_MASS, rel=0.01)


def test_inertias_physical(links: dict[str, ET.Element]) -> None:
    checked = 0
    for name, link in links.items():
        inertial = link.find("inertial")
        if inertial is None:
            continue
        assert inertial.find("origin") is not None, name
        inertia = inertia_matrix(inertial.find("inertia"))
        eig = np.sort(np.linalg.eigvalsh(inertia))
        assert eig[0] > 0.0, f"{name}: inertia not positive definite"
        assert eig[0] + eig[1] >= eig[2] * (1.0 - 1e-9), f"{name}: triangle inequality violated"
        checked += 1
    assert checked >= 21


def test_standing_height(
    links: dict[str, ET.Element], joints: dict[str, ET.Element], home_poses: dict[str, np.ndarray]
) -> None:
    top = -math.inf
    for name, link in links.items():
        for col in link.findall("collision"):
            pose = home_poses[name] @ origin_transform(col.find("origin"))
            top = max(top, geometry_z_extent(col.find("geometry"), pose)[1])
    bottoms = []
    for side in ("l", "r"):
        foot, _ = _sole_box(links, joints, side)
        col = links[foot].find("collision")
        pose = home_poses[foot] @ origin_transform(col.find("origin"))
        bottoms.append(geometry_z_extent(col.find("geometry"), pose)[0])
    assert bottoms[0] == pytest.approx(bottoms[1], abs=1e-9)
    assert bottoms[0] == pytest.approx(0.0, abs=1e-6), (
        "soles must touch the floor with pelvis at 0.72 m"
    )
    assert top - min(bottoms) == pytest.approx(HEIGHT, abs=0.02)


@pytest.mark.parametrize("side", ["l", "r"])
def test_sole_box_and_frame(
    links: dict[str, ET.Element],
    joints: dict[str, ET.Element],
    home_poses: dict[str, np.ndarray],
    side: str,
) -> None:
    foot, box = _sole_box(links, joints, side)
    size = _floats(box.get("size"))
    assert size[0] == pytest.approx(0.22, abs=0.02)
    assert size[1] == pytest.approx(0.13, abs=0.02)
    assert 0.02 <= size[2] <= 0.06
    # sole frame = centre of the box's bottom face, parallel to the world at home
    col_pose = home_poses[foot] @ origin_transform(links[foot].find("collision/origin"))
    bottom_centre = col_pose[:3, 3] - col_pose[:3, :3] @ np.array([0.0, 0.0, size[2] / 2.0])
    sole = home_poses[f"{side}_sole"]
    np.testing.assert_allclose(sole[:3, 3], bottom_centre, atol=1e-9)
    np.testing.assert_allclose(sole[:3, :3], np.eye(3), atol=1e-9)
    assert (sole[1, 3] > 0.0) == (side == "l")


def test_feet_side_by_side(home_poses: dict[str, np.ndarray]) -> None:
    left, right = home_poses["l_sole"][:3, 3], home_poses["r_sole"][:3, 3]
    assert left[0] == pytest.approx(right[0])
    assert left[2] == pytest.approx(right[2])
    assert left[1] == pytest.approx(-right[1])
    assert 0.1 < left[1] - right[1] < 0.3


def test_pinocchio_free_flyer(
    links: dict[str, ET.Element], home_poses: dict[str, np.ndarray]
) -> None:
    pin = pytest.importorskip("pinocchio")
    model = pin.buildModelFromUrdf(str(URDF_PATH), pin.JointModelFreeFlyer())
    assert model.nq == 28
    assert model.nv == 27
    assert pin.computeTotalMass(model) == pytest.approx(total_mass(links), rel=1e-9)
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    for side in ("l", "r"):
        sole = data.oMf[model.getFrameId(f"{side}_sole")].translation
        expected = home_poses[f"{side}_sole"][:3, 3] - np.array([0.0, 0.0, PELVIS_HEIGHT])
        np.testing.assert_allclose(sole, expected, atol=1e-9)
        assert sole[2] == pytest.approx(-PELVIS_HEIGHT)
