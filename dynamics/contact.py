"""Spring-damper floor contact at points on the soles (seed paper §IV-B, the f_r-i law).

Each contact point p (world), with velocity ṗ, is pushed by the floor z = h when
it is below it (penetration δ = h − p_z > 0):

* normal (paper):  f_z = K_f δ − K_d ṗ_z, clamped at f_z ≥ 0 so the floor never
  pulls (the paper's −K_f p_z − K_d v_z, which can pull on a point moving up);
* tangential, ``model: paper``: f_xy = −K_d ṗ_xy, the paper's viscous law;
* tangential, ``model: coulomb`` (the default): a spring-damper to an anchor
  a (where the point touched down), f_xy = −K_t (p_xy − a) − D_t ṗ_xy, limited to
  the Coulomb cone |f_xy| ≤ μ f_z; when the limit is hit the point slips and its
  anchor is dragged along so that the spring holds exactly μ f_z.

Why Coulomb is the default: the paper's viscous law has no static friction, so a
standing robot under any horizontal load creeps at f_xy / K_d, and no friction
limit, so a foot can never slip however hard it is pushed — both wrong for
walking, and the second is a loophole an RL policy finds. ``model: paper`` is
there to reproduce the paper.

The torque of each point force about the body origin, τ = r × f (paper: τ = p × f
about the world origin), enters the articulated-body algorithm as an external
body wrench.

Contact state per point (part of the simulator's flat state): its anchor
(x, y) and a flag that it is touching.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml
from numba import njit
from numpy.typing import NDArray

from .model import Model

Array = NDArray[np.float64]

CONFIG_DIR = Path(__file__).resolve().parents[1] / "configs"
SIM_YAML = CONFIG_DIR / "sim.yaml"

MODEL_PAPER = 0
MODEL_COULOMB = 1

# Indices into the packed floor parameter array.
FP_MODEL = 0
FP_HEIGHT = 1
FP_KF = 2
FP_KD = 3
FP_MU = 4
FP_KT = 5
FP_DT = 6
FP_COLS = 7


class ConfigError(ValueError):
    """An invalid configuration value; the message names the field."""


def as_number(val: object, field: str) -> float:
    """A finite float from a YAML value. PyYAML reads ``1.0e5`` (no sign in the exponent)
    as a string, so numeric strings are accepted too."""
    if isinstance(val, str):
        try:
            val = float(val)
        except ValueError:
            raise ConfigError(f"{field} must be a number, got {val!r}") from None
    if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val):
        raise ConfigError(f"{field} must be a finite number, got {val!r}")
    return float(val)


def _positive(d: dict, key: str, where: str, allow_zero: bool = False) -> float:
    if key not in d:
        raise ConfigError(f"{where}.{key} is missing")
    val = as_number(d[key], f"{where}.{key}")
    if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val):
        raise ConfigError(f"{where}.{key} must be a finite number, got {val!r}")
    if val < 0 or (val == 0 and not allow_zero):
        raise ConfigError(f"{where}.{key} must be {'≥' if allow_zero else '>'} 0, got {val!r}")
    return float(val)


@dataclass(frozen=True)
class FloorParams:
    """The floor of paper §IV-B: K_f, K_d per contact point, plus Coulomb friction."""

    model: str = "coulomb"
    height: float = 0.0
    stiffness: float = 1.0e5  # K_f, N/m per point
    damping: float = 100.0  # K_d, N·s/m per point (normal; also tangential in the paper model)
    friction: float = 0.8  # μ
    tangential_stiffness: float = 1.0e5  # K_t, N/m per point (coulomb)
    tangential_damping: float = 100.0  # D_t, N·s/m per point (coulomb)

    def packed(self) -> Array:
        out = np.zeros(FP_COLS)
        out[FP_MODEL] = MODEL_COULOMB if self.model == "coulomb" else MODEL_PAPER
        out[FP_HEIGHT] = self.height
        out[FP_KF] = self.stiffness
        out[FP_KD] = self.damping
        out[FP_MU] = self.friction
        out[FP_KT] = self.tangential_stiffness
        out[FP_DT] = self.tangential_damping
        return out

    @classmethod
    def from_dict(cls, d: dict, where: str = "floor") -> FloorParams:
        if not isinstance(d, dict):
            raise ConfigError(f"{where} must be a mapping, got {type(d).__name__}")
        known = set(cls.__dataclass_fields__)
        unknown = set(d) - known
        if unknown:
            raise ConfigError(f"{where}: unknown field(s) {sorted(unknown)}; known: {sorted(known)}")
        model = d.get("model", "coulomb")
        if model not in ("coulomb", "paper"):
            raise ConfigError(f"{where}.model must be 'coulomb' or 'paper', got {model!r}")
        h = as_number(d.get("height", 0.0), f"{where}.height")
        full = {**cls().__dict__, **d}
        return cls(
            model=model,
            height=float(h),
            stiffness=_positive(full, "stiffness", where),
            damping=_positive(full, "damping", where, allow_zero=True),
            friction=_positive(full, "friction", where, allow_zero=True),
            tangential_stiffness=_positive(full, "tangential_stiffness", where),
            tangential_damping=_positive(full, "tangential_damping", where, allow_zero=True),
        )


@dataclass(frozen=True)
class ContactPoints:
    """Contact spheres fixed on bodies (a point is a sphere of radius 0), grouped by body.

    ``foot[k]`` is the index into ``frames`` of the foot that point k belongs to, or −1
    for a point on any other link. Points are sorted by body; group g covers points
    ``group_start[g]:group_start[g+1]`` of body ``group_body[g]``, all inside the
    bounding sphere (``group_center[g]``, body frame; ``group_radius[g]``) that the
    kernel tests first.
    """

    body: NDArray[np.int64]  # (nc,)
    local: Array  # (nc, 3) sphere centres in the body frame
    radius: Array  # (nc,)
    foot: NDArray[np.int64]  # (nc,)
    frames: tuple[str, ...]  # the sole frames, one per foot
    group_start: NDArray[np.int64]  # (ng + 1,)
    group_body: NDArray[np.int64]  # (ng,)
    group_center: Array  # (ng, 3)
    group_radius: Array  # (ng,)
    n_sole: int = 0  # how many of the points are on the soles' bottom faces (the standing support)

    @property
    def count(self) -> int:
        return int(self.body.shape[0])

    @classmethod
    def build(cls, body, local, radius, foot, frames, n_sole: int = 0) -> ContactPoints:
        body = np.asarray(body, dtype=np.int64).reshape(-1)
        local = np.asarray(local, dtype=float).reshape(-1, 3)
        radius = np.asarray(radius, dtype=float).reshape(-1)
        foot = np.asarray(foot, dtype=np.int64).reshape(-1)
        order = np.argsort(body, kind="stable")
        body, local, radius, foot = body[order], local[order], radius[order], foot[order]
        starts, gbody, centres, radii = [0], [], [], []
        for b in np.unique(body):
            idx = np.flatnonzero(body == b)
            c = 0.5 * (local[idx].min(axis=0) + local[idx].max(axis=0))
            centres.append(c)
            radii.append(float(np.max(np.linalg.norm(local[idx] - c, axis=1) + radius[idx])))
            gbody.append(int(b))
            starts.append(int(idx[-1]) + 1)
        return cls(body, local, radius, foot, tuple(frames), np.array(starts, dtype=np.int64),
                   np.array(gbody, dtype=np.int64), np.array(centres).reshape(-1, 3), np.array(radii), int(n_sole))


def _bottom_face_gap(box, point: Array) -> float:
    """Distance from a point to the centre of a box's bottom (−z) face, both in the body frame."""
    centre = box.placement[:3, 3] - box.placement[:3, :3] @ np.array([0.0, 0.0, box.size[2] / 2])
    return float(np.linalg.norm(centre - point))


def _sole_points(model: Model, frames: tuple[str, ...], grid: tuple[int, int]):
    """An nx × ny grid on the bottom face of each sole's collision box (2 × 2 = its corners).

    The box is the collision box of the body that carries the sole frame whose bottom
    face centre is nearest the frame's origin. Also returns each foot's box.
    """
    nx, ny = grid
    if nx < 1 or ny < 1:
        raise ConfigError(f"contacts.grid must be two integers ≥ 1, got {list(grid)!r}")
    out, boxes_used = [], []
    for k, name in enumerate(frames):
        try:
            fid = model.frame_id(name)
        except KeyError as exc:
            raise ConfigError(f"contacts.frames: {exc.args[0]}") from None
        body = int(model.frame_parent[fid])
        boxes = [g for g in model.geometries if g.body == body and g.role == "collision" and g.kind == "box"]
        if not boxes:
            raise ConfigError(f"contacts.frames: the body of {name!r} has no collision <box> for points")
        box = min(boxes, key=lambda g, s=model.frame_placement[fid][:3, 3]: _bottom_face_gap(g, s))
        boxes_used.append(box)
        sx, sy, sz = box.size
        xs = [0.0] if nx == 1 else np.linspace(-sx / 2, sx / 2, nx)
        ys = [0.0] if ny == 1 else np.linspace(-sy / 2, sy / 2, ny)
        for x in xs:
            for y in ys:
                out.append((body, box.placement[:3, :3] @ np.array([x, y, -sz / 2]) + box.placement[:3, 3], 0.0, k))
    return out, boxes_used


def _geometry_points(geom, foot: int):
    """Contact spheres standing for a collision shape: box corners, a cylinder's two
    end caps (as spheres of its radius: a capsule), a sphere itself."""
    T = geom.placement
    pts = []
    if geom.kind == "box":
        sx, sy, sz = geom.size
        for x in (-sx / 2, sx / 2):
            for y in (-sy / 2, sy / 2):
                for z in (-sz / 2, sz / 2):
                    pts.append((T[:3, :3] @ np.array([x, y, z]) + T[:3, 3], 0.0))
    elif geom.kind == "cylinder":
        r, length = geom.size
        for z in (-length / 2 + r, length / 2 - r) if length > 2 * r else (0.0,):
            pts.append((T[:3, :3] @ np.array([0.0, 0.0, z]) + T[:3, 3], r))
    elif geom.kind == "sphere":
        pts.append((T[:3, 3].copy(), geom.size[0]))
    return [(geom.body, p, rho, foot) for p, rho in pts]


def contact_points_from_config(model: Model, cfg: dict) -> ContactPoints:
    """The contact set of a ``contacts:`` YAML section.

    ``frames`` (the soles, one per foot), then either ``grid: [nx, ny]`` (points on each
    sole's box) or ``points: [[x, y, z], ...]`` (in each sole frame, the same for every
    foot); ``bodies: true`` (default) adds spheres for every other collision shape
    (box corners, capsule caps, spheres) so that a fallen robot lies on the floor
    (paper Fig. 6); the foot boxes' upper corners count as foot points.
    """
    if not isinstance(cfg, dict):
        raise ConfigError("contacts must be a mapping")
    unknown = set(cfg) - {"frames", "grid", "points", "bodies"}
    if unknown:
        raise ConfigError(f"contacts: unknown field(s) {sorted(unknown)}; known: bodies, frames, grid, points")
    frames = cfg.get("frames", ["l_sole", "r_sole"])
    if not isinstance(frames, (list, tuple)) or not all(isinstance(f, str) for f in frames):
        raise ConfigError(f"contacts.frames must be a list of frame names, got {frames!r}")
    frames = tuple(frames)
    grid = cfg.get("grid", [2, 2])
    if not (isinstance(grid, (list, tuple)) and len(grid) == 2 and all(isinstance(g, int) for g in grid)):
        raise ConfigError(f"contacts.grid must be two integers, got {grid!r}")
    sole, boxes = _sole_points(model, frames, (int(grid[0]), int(grid[1])))
    if "points" in cfg:
        pts = np.asarray(cfg["points"], dtype=float) if isinstance(cfg["points"], list) else np.zeros(0)
        if pts.ndim != 2 or pts.shape[1] != 3 or not np.all(np.isfinite(pts)):
            raise ConfigError(f"contacts.points must be a list of [x, y, z], got {cfg['points']!r}")
        sole = []
        for k, name in enumerate(frames):
            fid = model.frame_id(name)
            T = model.frame_placement[fid]
            sole += [(int(model.frame_parent[fid]), T[:3, :3] @ p + T[:3, 3], 0.0, k) for p in pts]
    bodies = cfg.get("bodies", True)
    if not isinstance(bodies, bool):
        raise ConfigError(f"contacts.bodies must be true or false, got {bodies!r}")
    extra = []
    if bodies:
        foot_of = {box.body: k for k, box in enumerate(boxes)}
        for g in model.geometries:
            if g.role != "collision":
                continue
            if any(g is box for box in boxes):
                # the sole box: its upper corners (the lower ones are the sole points)
                extra += [pt for pt in _geometry_points(g, foot_of[g.body])
                          if (g.placement[:3, :3].T @ (pt[1] - g.placement[:3, 3]))[2] > 0]
            else:
                extra += _geometry_points(g, foot_of.get(g.body, -1))
    allpts = sole + extra
    if not allpts:
        return ContactPoints.build(np.zeros(0), np.zeros((0, 3)), np.zeros(0), np.zeros(0), frames)
    body, local, radius, foot = zip(*allpts, strict=True)
    return ContactPoints.build(body, np.array(local), radius, foot, frames, n_sole=len(sole))


def load_yaml(path: str | Path) -> dict:
    """A YAML mapping, or a ConfigError naming the file."""
    try:
        with open(path) as fh:
            data = yaml.safe_load(fh)
    except OSError as exc:
        raise ConfigError(f"cannot read {str(path)!r}: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({exc})") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level")
    return data


@njit(cache=True)
def point_force(floor: np.ndarray, px: float, py: float, pz: float, vx: float, vy: float, vz: float,
                anchor_x: float, anchor_y: float, touching: float):
    """World force (fx, fy, fz) of the floor on one point, and whether it slips (module doc)."""
    depth = floor[FP_HEIGHT] - pz
    if depth <= 0.0:
        return 0.0, 0.0, 0.0, False
    fz = floor[FP_KF] * depth - floor[FP_KD] * vz
    if fz <= 0.0:
        return 0.0, 0.0, 0.0, False
    if floor[FP_MODEL] == MODEL_PAPER:
        return -floor[FP_KD] * vx, -floor[FP_KD] * vy, fz, False
    if touching > 0.5:
        ex, ey = px - anchor_x, py - anchor_y
    else:
        ex, ey = 0.0, 0.0
    fx = -floor[FP_KT] * ex - floor[FP_DT] * vx
    fy = -floor[FP_KT] * ey - floor[FP_DT] * vy
    ft = math.sqrt(fx * fx + fy * fy)
    limit = floor[FP_MU] * fz
    if ft > limit:
        s = limit / ft
        return fx * s, fy * s, fz, True
    return fx, fy, fz, False
