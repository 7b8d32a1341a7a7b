"""Pinocchio loaded from the same URDF as our model, joints matched by name; error helpers."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

import dynamics as dyn

pin = pytest.importorskip("pinocchio")


@dataclass
class PinPair:
    """Our model and Pinocchio's, built from one URDF, with joints matched by name."""

    model: dyn.Model
    data: dyn.Data
    pmodel: object
    pdata: object
    perm_q: np.ndarray  # our q index k ↦ Pinocchio's q index perm_q[k]
    perm_v: np.ndarray
    body_to_pin_joint: np.ndarray  # our body i ↦ Pinocchio joint id

    def q_to_pin(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros(self.pmodel.nq)
        out[self.perm_q] = q
        return out

    def v_to_pin(self, v: np.ndarray) -> np.ndarray:
        out = np.zeros(self.pmodel.nv)
        out[self.perm_v] = v
        return out

    def v_from_pin(self, vp: np.ndarray) -> np.ndarray:
        return np.asarray(vp)[self.perm_v]

    def matrix_from_pin(self, Mp: np.ndarray) -> np.ndarray:
        return np.asarray(Mp)[np.ix_(self.perm_v, self.perm_v)]


def make_pin_pair(model: dyn.Model, urdf_text: str) -> PinPair:
    pmodel = pin.buildModelFromXML(urdf_text, pin.JointModelFreeFlyer())
    assert pmodel.nq == model.nq and pmodel.nv == model.nv
    perm_q = list(range(7))
    perm_v = list(range(6))
    body_to_pin = [pmodel.getJointId("root_joint")]
    for name in model.joint_names:
        jid = pmodel.getJointId(name)
        assert pmodel.nqs[jid] == 1, f"{name}: Pinocchio gives it {pmodel.nqs[jid]} coordinates"
        perm_q.append(pmodel.idx_qs[jid])
        perm_v.append(pmodel.idx_vs[jid])
        body_to_pin.append(jid)
    return PinPair(model, model.create_data(), pmodel, pmodel.createData(),
                   np.array(perm_q), np.array(perm_v), np.array(body_to_pin))



def rel_err(ours: np.ndarray, ref: np.ndarray) -> float:
    """Normwise relative error max|ours − ref| / max|ref| (max|ref| floored at 1e-300)."""
    ours = np.asarray(ours, dtype=float)
    ref = np.asarray(ref, dtype=float)
    return float(np.max(np.abs(ours - ref)) / max(np.max(np.abs(ref)), 1e-300))


def random_state(model: dyn.Model, rng: np.random.Generator):
    """A random configuration within the joint limits, velocity and acceleration."""
    q = dyn.random_configuration(model, rng)
    v = rng.normal(size=model.nv)
    a = rng.normal(size=model.nv)
    return q, v, a


@dataclass
class RobotWorld:
    """What Pinocchio and the simulator's per-point contact forces say about one robot, world frame."""

    com: np.ndarray  # (3,)
    sole_xy: np.ndarray  # (2, 2) left, right sole frame origin (x, y)
    sole_yaw: np.ndarray  # (2,) heading of each sole frame's x axis
    zmp: np.ndarray | None  # (2,) Σ f_z r / Σ f_z over the contact points' lowest points, None off the floor
    foot_fz: np.ndarray  # (2,) Σ f_z over each foot's points
    pelvis: np.ndarray  # (3, 3) the pelvis rotation
    non_foot: bool  # a point of a non-foot link pressed on the floor
    omega: np.ndarray | None  # (3,) pelvis angular velocity, world frame (when v was given)


class ContactKinematics:
    """Pinocchio on a simulator's URDF: the COG, the sole frames, the simulator's contact points (each sphere's body,
    centre in the body frame and radius; a point is on a foot when it sits on the body carrying that foot's sole
    frame) and m g from Pinocchio's inertias."""

    def __init__(self, pp: PinPair, sim) -> None:
        self.pp = pp
        pm = pp.pmodel
        self.fid = [pm.getFrameId(f"{s}_sole") for s in "lr"]
        foot_joint = [pm.frames[f].parentJoint for f in self.fid]
        cp = sim.contacts
        self.point_joint = np.asarray(pp.body_to_pin_joint)[cp.body]
        self.point_local = np.array(cp.local, dtype=float)
        self.point_radius = np.array(cp.radius, dtype=float)
        self.point_foot = np.select([self.point_joint == foot_joint[0], self.point_joint == foot_joint[1]], [0, 1], -1)
        assert (self.point_foot == 0).sum() > 0 and (self.point_foot == 1).sum() > 0
        self.root = int(pp.body_to_pin_joint[0])
        self.mg = sum(inertia.mass for inertia in pm.inertias) * float(np.linalg.norm(pm.gravity.linear))
        self.floor = float(sim.floor.height)

    def world(self, q: np.ndarray, forces: np.ndarray, v: np.ndarray | None = None) -> RobotWorld:
        pm, pd = self.pp.pmodel, self.pp.pdata
        qp = self.pp.q_to_pin(q)
        com = np.array(pin.centerOfMass(pm, pd, qp))  # runs the forward kinematics
        omega = None
        if v is not None:
            pin.forwardKinematics(pm, pd, qp, self.pp.v_to_pin(v))
            omega = np.array(pin.getVelocity(pm, pd, self.root, pin.LOCAL_WORLD_ALIGNED).angular)
        pin.updateFramePlacements(pm, pd)
        xy, yaw = np.zeros((2, 2)), np.zeros(2)
        for f, fid in enumerate(self.fid):
            M = pd.oMf[fid]
            xy[f] = M.translation[:2]
            yaw[f] = np.arctan2(M.rotation[1, 0], M.rotation[0, 0])
        fz = forces[:, 2]
        assert np.all(fz >= 0.0), "the floor only pushes"
        total = fz.sum()
        zmp = None
        if total > 0.0:
            pts = np.array(
                [pd.oMi[int(j)].act(r) for j, r in zip(self.point_joint, self.point_local, strict=True)]
            ) - np.outer(self.point_radius, [0.0, 0.0, 1.0])  # each sphere's lowest point
            zmp = (fz[:, None] * pts).sum(axis=0)[:2] / total
        foot = np.array([fz[self.point_foot == f].sum() for f in range(2)])
        pelvis = np.array(pd.oMi[self.root].rotation)
        return RobotWorld(com, xy, yaw, zmp, foot, pelvis, bool(((fz > 0.0) & (self.point_foot < 0)).any()), omega)
