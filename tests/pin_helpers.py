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
