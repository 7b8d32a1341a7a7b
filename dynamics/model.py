"""The robot model: a URDF read once into frozen arrays, and a preallocated ``Data``.

``Model`` follows Pinocchio's split: the model is never modified by algorithms;
every result and scratch buffer lives in a :class:`Data` made by
``model.create_data()``.

Bodies and joints
-----------------
The URDF tree is walked depth first from its root link, children in file order.
Every moving joint (``revolute``, ``continuous``, ``prismatic``) starts a new
*body*; links hung on ``fixed`` joints are merged into the body of their parent
(their inertia is added to it and they stay available as *frames*), exactly as
Pinocchio does. Body 0 is the root link, carried by a free-floating base; body
``i ≥ 1`` is moved by joint ``i − 1`` of :attr:`Model.joint_names`. A body's
frame is the frame of the link its joint moves (the URDF joint frame).

Configuration and velocity (Pinocchio's free-flyer layout)
----------------------------------------------------------
``q = [x, y, z, qx, qy, qz, qw, θ_1 … θ_n]``: base position in the world, base
orientation as a unit quaternion in (x, y, z, w) order, joint positions.
``v = [v_base (3), ω_base (3), θ̇_1 … θ̇_n]``: the base *body* twist (MLS
eq. 2.33, linear part first, both parts in the base frame), joint rates.
``nq = n + 7`` and ``nv = n + 6``. A ``continuous`` joint is a revolute joint
without limits and takes one coordinate (Pinocchio uses two: cos, sin).

The screw model (seed paper eqs. 2, 3 and 8)
--------------------------------------------
For each joint the loader derives its screw axis in its own body frame
(``axis_body``, the Park–Bobrow–Ploen form ``T_{λ,i}(θ) = X_i e^{[A_i] θ}``) and the
same axis as a spatial twist ξ_i of the root frame at the home configuration
(``twist_home``, paper eq. 8, MLS eq. 3.3), plus the home frames g_st(0) of every
body and of every body's COG (paper eq. 2), the COG frame's axes being the
principal axes of inertia so that the inertia is diagonal as in paper eq. 3.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from . import lie

Array = NDArray[np.float64]

JOINT_FREE = 0
JOINT_REVOLUTE = 1
JOINT_PRISMATIC = 2

# Columns of Model.body_kin (one row per body), read by the compiled kernels.
KIN_ROT = 0  # 9: rotation of the body frame in its parent body frame at θ = 0, row-major
KIN_POS = 9  # 3: origin of the body frame in its parent body frame at θ = 0
KIN_AXIS = 12  # 6: joint screw axis (v, ω) in the body frame
KIN_MASS = 18  # 1: body mass (links on fixed joints merged in)
KIN_H = 19  # 3: first mass moment m·c, c the COG in the body frame
KIN_INERTIA = 22  # 9: rotational inertia about the body-frame origin, body axes, row-major
KIN_G6 = 31  # 36: the spatial inertia G_i (6 × 6, row-major), for the ABA
KIN_COLS = 67

# Columns of Model.topology.
TOPO_PARENT = 0
TOPO_TYPE = 1
TOPO_IQ = 2
TOPO_IV = 3
TOPO_AXIS = 4  # k ∈ {0, 1, 2} when X_i's rotation is 1 and the revolute axis is ±e_k; −1 otherwise
TOPO_COLS = 5

REPO_ROOT = Path(__file__).resolve().parents[1]
RH1_URDF = REPO_ROOT / "configs" / "rh1.urdf"


class URDFError(ValueError):
    """A URDF that cannot be read; the message names the offending element."""


@dataclass(frozen=True)
class Geometry:
    """A visual or collision shape attached to a body.

    ``kind`` is ``box`` (``size`` = full extents x, y, z), ``cylinder``
    (``size`` = radius, length; axis z), ``sphere`` (``size`` = radius,) or ``mesh``
    (``size`` = scale x, y, z; ``mesh`` = file name).
    """

    link: str
    body: int
    role: str
    kind: str
    size: tuple[float, ...]
    placement: Array  # 4×4, in the body frame
    rgba: tuple[float, float, float, float] | None = None
    mesh: str | None = None


def _frozen(a: NDArray) -> NDArray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Model:
    """A tree-shaped robot on a free-floating base, read from a URDF (see the module doc).

    Array attributes are read-only. Per-body arrays have ``nbodies`` rows, per-joint
    arrays ``njoints = nbodies − 1`` rows in :attr:`joint_names` order.
    """

    name: str
    body_names: tuple[str, ...]
    joint_names: tuple[str, ...]
    frame_names: tuple[str, ...]
    topology: NDArray[np.int64]  # (nb, TOPO_COLS): parent body, joint type, q index, v index, aligned axis
    body_kin: Array  # (nb, KIN_COLS) packed kinematics and inertia (see KIN_*)
    home_placement: Array  # (nb, 4, 4) X_i: body frame in its parent body frame at θ = 0
    axis_body: Array  # (nb, 6) A_i: joint screw (v, ω) in the body frame
    twist_home: Array  # (nb, 6) ξ_i: joint twist in the root frame at home (paper eq. 8)
    home_pose: Array  # (nb, 4, 4) g_st_i(0): body frame in the root frame at home (eq. 2)
    mass: Array  # (nb,)
    com: Array  # (nb, 3) COG in the body frame
    inertia_com: Array  # (nb, 3, 3) rotational inertia about the COG, body axes
    principal_inertia: Array  # (nb, 3) diag(I_x, I_y, I_z) of paper eq. 3
    cog_placement: Array  # (nb, 4, 4) principal COG frame in the body frame
    cog_home_pose: Array  # (nb, 4, 4) COG frames in the root frame at home (paper eq. 2)
    spatial_inertia: Array  # (nb, 6, 6) [[m I, −m ĉ], [m ĉ, I_c − m ĉ ĉ]] in the body frame
    q_lower: Array  # (nj,)
    q_upper: Array  # (nj,)
    velocity_limit: Array  # (nj,)
    effort_limit: Array  # (nj,)
    damping: Array  # (nj,)
    friction: Array  # (nj,)
    frame_parent: NDArray[np.int64]  # (nf,) body of each frame
    frame_placement: Array  # (nf, 4, 4) frame in its body frame
    gravity: Array  # (3,) world-frame gravitational acceleration
    geometries: tuple[Geometry, ...] = field(default=())
    source: str = ""

    @property
    def nbodies(self) -> int:
        return len(self.body_names)

    @property
    def njoints(self) -> int:
        return len(self.joint_names)

    @property
    def nq(self) -> int:
        return 7 + self.njoints

    @property
    def nv(self) -> int:
        return 6 + self.njoints

    @property
    def nframes(self) -> int:
        return len(self.frame_names)

    @property
    def parent(self) -> NDArray[np.int64]:
        """Parent body of each body (−1 for the root)."""
        return self.topology[:, TOPO_PARENT]

    @property
    def total_mass(self) -> float:
        return float(self.mass.sum())

    def frame_id(self, name: str) -> int:
        """Index of a frame (every URDF link is a frame) by name."""
        try:
            return self.frame_names.index(name)
        except ValueError:
            raise KeyError(f"no frame named {name!r}; frames: {', '.join(self.frame_names)}") from None

    def joint_id(self, name: str) -> int:
        """Index of an actuated joint in q[7:] and v[6:] order."""
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise KeyError(f"no joint named {name!r}; joints: {', '.join(self.joint_names)}") from None

    def body_id(self, name: str) -> int:
        """Body carrying the link ``name`` (a merged link gives its parent body)."""
        return int(self.frame_parent[self.frame_id(name)])

    def neutral_configuration(self) -> Array:
        """The home configuration: base at the origin, identity orientation, θ = 0."""
        q = np.zeros(self.nq)
        q[6] = 1.0
        return q

    def create_data(self) -> Data:
        return Data(self)

    def __repr__(self) -> str:
        return (
            f"Model({self.name!r}, nq={self.nq}, nv={self.nv}, bodies={self.nbodies}, "
            f"frames={self.nframes}, mass={self.total_mass:.3f} kg)"
        )


class Data:
    """Preallocated results and scratch for one :class:`Model` (Pinocchio's ``Data``).

    Algorithms write here and return views of these arrays: copy a result to
    keep it past the next call.
    """

    def __init__(self, model: Model) -> None:
        nb, nv, nf = model.nbodies, model.nv, model.nframes
        self.oMi = np.zeros((nb, 4, 4))  # body frames in the world
        self.oMf = np.zeros((nf, 4, 4))  # frames in the world
        self.joint_twists = np.zeros((nb, 6))  # ξ'_i: joint twists in the world (eq. 8)
        self.poe = np.zeros((nb, 4, 4))  # g_b e^{ξ1 θ1} ⋯ e^{ξi θi}
        self.exp_work = np.zeros((4, 4))
        # Recursive-algorithm scratch, one row per body:
        # [0:9] R_{λ,i}, [9:12] p_{λ,i}, [12:18] V_i, [18:24] V̇_i, [24:30] F_i.
        self.body_work = np.zeros((nb, 30))
        # Composite rigid-body inertias: [0] m, [1:4] m c, [4:13] I about the origin.
        self.composite = np.zeros((nb, 13))
        self.subtree = np.zeros((nb, 4))  # subtree mass and mass-weighted world COG
        self.fbuf = np.zeros((2, 6))
        self.aba_work = np.zeros((nb, 56))  # see dynamics.aba.AB_*
        self.aba_scratch = np.zeros(84)
        self.ddq = np.zeros(nv)
        self.fext_zero = np.zeros((nb, 6))  # read-only by convention
        self.zero_v = np.zeros(nv)
        self.zero_nb = np.zeros(nb)  # read-only by convention: a zero velocity/acceleration
        self.tau = np.zeros(nv)
        self.nle = np.zeros(nv)
        self.g = np.zeros(nv)
        self.M = np.zeros((nv, nv))
        self.com = np.zeros(3)
        self.Jcom = np.zeros((3, nv))
        self.J = np.zeros((6, nv))


# ---------------------------------------------------------------------------
# URDF reading


def _floats(text: str | None, n: int, where: str, default: tuple[float, ...] | None = None):
    if text is None:
        if default is None:
            raise URDFError(f"{where}: missing value")
        return np.array(default, dtype=float)
    try:
        vals = [float(t) for t in text.split()]
    except ValueError:
        raise URDFError(f"{where}: expected {n} numbers, got {text!r}") from None
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise URDFError(f"{where}: expected {n} finite numbers, got {text!r}")
    return np.array(vals)


def _float_attr(el: ET.Element, attr: str, where: str, default: float | None = None) -> float:
    text = el.get(attr)
    if text is None:
        if default is None:
            raise URDFError(f"{where}: missing attribute {attr!r}")
        return default
    try:
        val = float(text)
    except ValueError:
        raise URDFError(f"{where}: attribute {attr}={text!r} is not a number") from None
    if math.isnan(val):
        raise URDFError(f"{where}: attribute {attr} is NaN")
    return val


def _origin(el: ET.Element | None, where: str) -> Array:
    """<origin xyz rpy> as a 4×4 transform (identity when absent)."""
    if el is None:
        return np.eye(4)
    xyz = _floats(el.get("xyz"), 3, f"{where} <origin xyz>", (0.0, 0.0, 0.0))
    rpy = _floats(el.get("rpy"), 3, f"{where} <origin rpy>", (0.0, 0.0, 0.0))
    return lie.transform(lie.rpy_to_rotation(rpy), xyz)


def _read_inertial(link: ET.Element, name: str):
    """Mass, COG and inertia about the COG, all in the link frame (URDF <inertial>)."""
    inertial = link.find("inertial")
    if inertial is None:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    where = f"link {name!r} <inertial>"
    T = _origin(inertial.find("origin"), where)
    mass_el = inertial.find("mass")
    if mass_el is None:
        raise URDFError(f"{where}: missing <mass>")
    m = _float_attr(mass_el, "value", f"{where} <mass>")
    if m < 0.0:
        raise URDFError(f"{where} <mass>: negative mass {m}")
    I_el = inertial.find("inertia")
    if I_el is None:
        raise URDFError(f"{where}: missing <inertia>")
    w = f"{where} <inertia>"
    ixx, ixy, ixz = (_float_attr(I_el, k, w) for k in ("ixx", "ixy", "ixz"))
    iyy, iyz, izz = (_float_attr(I_el, k, w) for k in ("iyy", "iyz", "izz"))
    I = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    eig = np.linalg.eigvalsh(I)
    if eig[0] < -1e-12 * max(1.0, eig[-1]):
        raise URDFError(f"{w}: inertia is not positive semi-definite (eigenvalues {eig})")
    R = T[:3, :3]
    return m, T[:3, 3].copy(), R @ I @ R.T


def _read_materials(root: ET.Element) -> dict[str, tuple[float, ...]]:
    """Robot-level <material name><color rgba/></material> definitions."""
    out = {}
    for k, mat in enumerate(root.findall("material")):
        color = mat.find("color")
        if color is not None:
            out[mat.get("name", "")] = tuple(
                _floats(color.get("rgba"), 4, f"<material> #{k} {mat.get('name')!r} <color rgba>"))
    return out


def _read_geometries(link: ET.Element, name: str, materials: dict[str, tuple[float, ...]]):
    out = []
    for role in ("visual", "collision"):
        for k, el in enumerate(link.findall(role)):
            where = f"link {name!r} <{role}> #{k}"
            T = _origin(el.find("origin"), where)
            geo = el.find("geometry")
            if geo is None or len(geo) == 0:
                raise URDFError(f"{where}: missing <geometry>")
            shape = geo[0]
            mesh = None
            if shape.tag == "box":
                size = tuple(_floats(shape.get("size"), 3, f"{where} <box size>"))
            elif shape.tag == "cylinder":
                size = (
                    _float_attr(shape, "radius", f"{where} <cylinder>"),
                    _float_attr(shape, "length", f"{where} <cylinder>"),
                )
            elif shape.tag == "sphere":
                size = (_float_attr(shape, "radius", f"{where} <sphere>"),)
            elif shape.tag == "mesh":
                mesh = shape.get("filename")
                if not mesh:
                    raise URDFError(f"{where} <mesh>: missing attribute 'filename'")
                size = tuple(_floats(shape.get("scale"), 3, f"{where} <mesh scale>", (1, 1, 1)))
            else:
                raise URDFError(f"{where}: unknown geometry <{shape.tag}>")
            rgba = None
            mat = el.find("material")
            if mat is not None:
                if mat.find("color") is not None:
                    rgba = tuple(_floats(mat.find("color").get("rgba"), 4, f"{where} <color rgba>"))
                else:
                    rgba = materials.get(mat.get("name", ""))
            out.append((role, shape.tag, tuple(float(s) for s in size), T, rgba, mesh))
    return out


def load_model(path: str | Path, gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)) -> Model:
    """Read a URDF file into a :class:`Model` on a free-floating base.

    Any tree of ``revolute``, ``continuous``, ``prismatic`` and ``fixed`` joints is
    accepted. A malformed file raises :class:`URDFError` naming the element.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise URDFError(f"cannot read URDF {str(path)!r}: {exc.strerror}") from None
    return load_model_from_string(text, gravity=gravity, source=str(path))


def load_model_from_string(
    urdf: str,
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81),
    source: str = "<string>",
) -> Model:
    """Like :func:`load_model`, from the URDF text itself."""
    gravity_arr = np.asarray(gravity, dtype=float)
    if gravity_arr.shape != (3,) or not np.all(np.isfinite(gravity_arr)):
        raise ValueError(f"gravity must be 3 finite numbers, got {gravity!r}")
    try:
        root = ET.fromstring(urdf)
    except ET.ParseError as exc:
        raise URDFError(f"{source}: not well-formed XML ({exc})") from None
    if root.tag != "robot":
        raise URDFError(f"{source}: root element is <{root.tag}>, expected <robot>")

    links: dict[str, ET.Element] = {}
    for el in root.findall("link"):
        name = el.get("name")
        if not name:
            raise URDFError("<link> without a 'name' attribute")
        if name in links:
            raise URDFError(f"link {name!r} is defined twice")
        links[name] = el
    if not links:
        raise URDFError(f"{source}: no <link> elements")

    children: dict[str, list[ET.Element]] = {n: [] for n in links}
    child_of: dict[str, str] = {}
    seen_joints: set[str] = set()
    for el in root.findall("joint"):
        jname = el.get("name")
        if not jname:
            raise URDFError("<joint> without a 'name' attribute")
        if jname in seen_joints:
            raise URDFError(f"joint {jname!r} is defined twice")
        seen_joints.add(jname)
        for tag in ("parent", "child"):
            sub = el.find(tag)
            if sub is None or not sub.get("link"):
                raise URDFError(f"joint {jname!r}: missing <{tag} link=...>")
            if sub.get("link") not in links:
                raise URDFError(f"joint {jname!r}: <{tag} link={sub.get('link')!r}> names no <link>")
        parent, child = el.find("parent").get("link"), el.find("child").get("link")
        if parent == child:
            raise URDFError(f"joint {jname!r}: parent and child are the same link {child!r}")
        if child in child_of:
            raise URDFError(f"joint {jname!r}: link {child!r} already has parent joint {child_of[child]!r}")
        child_of[child] = jname
        children[parent].append(el)

    roots = [n for n in links if n not in child_of]
    if len(roots) != 1:
        raise URDFError(f"{source}: expected one root link, found {roots or 'none (a cycle)'}")

    # Depth-first walk: moving joints make bodies, fixed joints merge into frames.
    body_names: list[str] = [roots[0]]
    joint_names: list[str] = []
    parent_body = [-1]
    jtype = [JOINT_FREE]
    placement = [np.eye(4)]  # X_i
    axis = [np.zeros(6)]
    limits = [(-np.inf, np.inf, np.inf, np.inf, 0.0, 0.0)]
    frame_names: list[str] = []
    frame_parent: list[int] = []
    frame_placement: list[Array] = []
    link_items: list[tuple[str, int, Array]] = []  # link, body, placement in body

    def visit(link: str, body: int, T_body_link: Array) -> None:
        if link in frame_names:
            raise URDFError(f"link {link!r} is reached twice (the joint graph is not a tree)")
        frame_names.append(link)
        frame_parent.append(body)
        frame_placement.append(T_body_link)
        link_items.append((link, body, T_body_link))
        for jel in children[link]:
            jname = jel.get("name")
            kind = jel.get("type")
            child = jel.find("child").get("link")
            where = f"joint {jname!r}"
            T_joint = T_body_link @ _origin(jel.find("origin"), where)
            if kind == "fixed":
                visit(child, body, T_joint)
                continue
            if kind not in ("revolute", "continuous", "prismatic"):
                raise URDFError(
                    f"{where}: unsupported type {kind!r} (revolute, continuous, prismatic, fixed)")
            ax = _floats(jel.find("axis").get("xyz") if jel.find("axis") is not None else None,
                         3, f"{where} <axis xyz>", (1.0, 0.0, 0.0))
            norm = float(np.linalg.norm(ax))
            if norm < 1e-9:
                raise URDFError(f"{where} <axis xyz>: zero axis")
            ax = ax / norm
            lim = jel.find("limit")
            if kind == "continuous":
                lo, hi = -np.inf, np.inf
                vel = _float_attr(lim, "velocity", f"{where} <limit>", np.inf) if lim is not None else np.inf
                eff = _float_attr(lim, "effort", f"{where} <limit>", np.inf) if lim is not None else np.inf
            else:
                if lim is None:
                    raise URDFError(f"{where} ({kind}): missing <limit> (the URDF spec requires it)")
                lo = _float_attr(lim, "lower", f"{where} <limit>", 0.0)
                hi = _float_attr(lim, "upper", f"{where} <limit>", 0.0)
                vel = _float_attr(lim, "velocity", f"{where} <limit>")
                eff = _float_attr(lim, "effort", f"{where} <limit>")
                if hi < lo:
                    raise URDFError(f"{where} <limit>: upper {hi} < lower {lo}")
            if vel < 0.0 or eff < 0.0:
                raise URDFError(f"{where} <limit>: negative velocity or effort")
            dyn = jel.find("dynamics")
            damp = _float_attr(dyn, "damping", f"{where} <dynamics>", 0.0) if dyn is not None else 0.0
            fric = _float_attr(dyn, "friction", f"{where} <dynamics>", 0.0) if dyn is not None else 0.0
            body_names.append(child)
            joint_names.append(jname)
            parent_body.append(body)
            placement.append(T_joint)
            if kind == "prismatic":
                jtype.append(JOINT_PRISMATIC)
                axis.append(lie.prismatic_twist(ax))
            else:
                jtype.append(JOINT_REVOLUTE)
                axis.append(lie.revolute_twist(ax, np.zeros(3)))
            limits.append((lo, hi, vel, eff, damp, fric))
            visit(child, len(body_names) - 1, np.eye(4))

    visit(roots[0], 0, np.eye(4))
    missing = [n for n in links if n not in frame_names]
    if missing:
        raise URDFError(f"{source}: links not connected to the root {roots[0]!r}: {missing}")

    nb = len(body_names)
    materials = _read_materials(root)
    # Inertia of each body: its links merged, about the body COG in body axes.
    mass = np.zeros(nb)
    first_moment = np.zeros((nb, 3))
    I_origin = np.zeros((nb, 3, 3))
    geometries: list[Geometry] = []
    for link, body, T in link_items:
        m, c_link, I_link = _read_inertial(links[link], link)
        R = T[:3, :3]
        c = R @ c_link + T[:3, 3]
        C = lie.hat3(c)
        mass[body] += m
        first_moment[body] += m * c
        I_origin[body] += R @ I_link @ R.T - m * C @ C  # parallel axis (Steiner)
        for role, kind, size, Tg, rgba, mesh in _read_geometries(links[link], link, materials):
            rgba = None if rgba is None else tuple(float(c) for c in rgba)
            geometries.append(Geometry(link, body, role, kind, size, _frozen(T @ Tg), rgba, mesh))

    com = np.zeros((nb, 3))
    inertia_com = np.zeros((nb, 3, 3))
    principal = np.zeros((nb, 3))
    cog_placement = np.tile(np.eye(4), (nb, 1, 1))
    spatial_inertia = np.zeros((nb, 6, 6))
    for i in range(nb):
        if mass[i] > 0.0:
            com[i] = first_moment[i] / mass[i]
        C = lie.hat3(com[i])
        inertia_com[i] = I_origin[i] + mass[i] * C @ C
        inertia_com[i] = 0.5 * (inertia_com[i] + inertia_com[i].T)
        evals, evecs = np.linalg.eigh(inertia_com[i])
        if np.linalg.det(evecs) < 0.0:
            evecs[:, 0] = -evecs[:, 0]
        principal[i] = evals
        cog_placement[i] = lie.transform(evecs, com[i])
        spatial_inertia[i, :3, :3] = mass[i] * np.eye(3)
        spatial_inertia[i, :3, 3:] = -mass[i] * C
        spatial_inertia[i, 3:, :3] = mass[i] * C
        spatial_inertia[i, 3:, 3:] = I_origin[i]

    # Home frames and spatial twists at home (paper eqs. 2 and 8).
    home_pose = np.zeros((nb, 4, 4))
    twist_home = np.zeros((nb, 6))
    for i in range(nb):
        home_pose[i] = placement[i] if parent_body[i] < 0 else home_pose[parent_body[i]] @ placement[i]
        twist_home[i] = lie.adjoint(home_pose[i]) @ axis[i]
    cog_home = home_pose @ cog_placement

    topology = np.zeros((nb, TOPO_COLS), dtype=np.int64)
    body_kin = np.zeros((nb, KIN_COLS))
    for i in range(nb):
        aligned = -1
        if jtype[i] == JOINT_REVOLUTE and np.array_equal(placement[i][:3, :3], np.eye(3)):
            w = axis[i][3:]
            hits = np.flatnonzero(np.abs(w) == 1.0)
            if len(hits) == 1 and np.count_nonzero(w) == 1:
                aligned = int(hits[0])
        topology[i] = (parent_body[i], jtype[i], 0 if i == 0 else 6 + i, 0 if i == 0 else 5 + i, aligned)
        body_kin[i, KIN_ROT:KIN_ROT + 9] = placement[i][:3, :3].ravel()
        body_kin[i, KIN_POS:KIN_POS + 3] = placement[i][:3, 3]
        body_kin[i, KIN_AXIS:KIN_AXIS + 6] = axis[i]
        body_kin[i, KIN_MASS] = mass[i]
        body_kin[i, KIN_H:KIN_H + 3] = first_moment[i]
        body_kin[i, KIN_INERTIA:KIN_INERTIA + 9] = I_origin[i].ravel()
        body_kin[i, KIN_G6:KIN_G6 + 36] = spatial_inertia[i].ravel()

    lim = np.array(limits[1:]).reshape(-1, 6)
    return Model(
        name=root.get("name", ""),
        body_names=tuple(body_names),
        joint_names=tuple(joint_names),
        frame_names=tuple(frame_names),
        topology=_frozen(topology),
        body_kin=_frozen(body_kin),
        home_placement=_frozen(np.array(placement)),
        axis_body=_frozen(np.array(axis)),
        twist_home=_frozen(twist_home),
        home_pose=_frozen(home_pose),
        mass=_frozen(mass),
        com=_frozen(com),
        inertia_com=_frozen(inertia_com),
        principal_inertia=_frozen(principal),
        cog_placement=_frozen(cog_placement),
        cog_home_pose=_frozen(cog_home),
        spatial_inertia=_frozen(spatial_inertia),
        q_lower=_frozen(lim[:, 0].copy()),
        q_upper=_frozen(lim[:, 1].copy()),
        velocity_limit=_frozen(lim[:, 2].copy()),
        effort_limit=_frozen(lim[:, 3].copy()),
        damping=_frozen(lim[:, 4].copy()),
        friction=_frozen(lim[:, 5].copy()),
        frame_parent=_frozen(np.array(frame_parent, dtype=np.int64)),
        frame_placement=_frozen(np.array(frame_placement)),
        gravity=_frozen(gravity_arr),
        geometries=tuple(geometries),
        source=source,
    )


def rh1_model() -> Model:
    """The bundled Rh-1 humanoid (``configs/rh1.urdf``): nq = 28, nv = 27."""
    return load_model(RH1_URDF)
