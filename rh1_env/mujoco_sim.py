"""The MuJoCo backend: N Rh-1 robots in MuJoCo behind the simulator interface of :mod:`rh1_env.physics`.

``MujocoBatchSimulator`` has the members of :class:`dynamics.BatchSimulator` that the environment core uses
(reset, step with PD targets and feed-forward torques, COG, ZMP, foot forces, sole poses, contacts, pushes,
floor parameters), so ``gymnasium.make("Rh1Walk-v1", backend="mujoco")`` runs the same references, rewards
and observations on MuJoCo's physics (sim-to-sim, ``docs/sim2sim.md``). MuJoCo is an optional dependency
(``pip install .[mujoco]``): it is imported when a backend is built, never by ``import rh1_env``.

**Model.** ``configs/rh1.urdf`` through MuJoCo's own model building (``mujoco.MjSpec.from_file``), then a
free joint on the pelvis (the URDF root, which MuJoCo would otherwise weld to the world), a floor plane,
one position-and-torque actuator per joint, gravity and the time step of ``configs/sim.yaml``. Robot geoms
do not collide with each other (as in our simulator); each touches the floor through an explicit
``<pair>`` whose parameters carry ours.

**Floor normal force: the mapping onto solref/solimp.** A contact row of MuJoCo with impedance d
(``solimp = (d, d, …)``, flat) and the direct reference ``solref = (−k, −b)`` has
K = k/d², B = b/d, a_ref = −B v − K d r (``mj_makeImpedance``, ``mj_referenceConstraint``) and the
regulariser R = (1 − d)/d · Â, Â the row's approximate inverse inertia, here the foot body's translational
``body_invweight0`` (``mj_diagApprox``). Its force solves f = (a_ref − a₀ − A f)/R (MuJoCo's soft
constraint, Todorov 2014), that is f = a_ref/R − (a₀ + A f)/R where (a₀ + A f)/R = O(d·A/Â)·f. With

    k = K_f (1 − d) Â,   b = K_d (1 − d) Â

a_ref/R = K_f δ − K_d ṗ_z: our floor's law (``docs/simulator.md``, seed paper §IV-B) per contact, up to a
relative O(d) from the constraint's own inertia term (d = 0.01: ≤ 1 % of the force). A contact force never
pulls in either simulator. Box–plane collision gives the same 4 sole corners as our ``contacts.grid: [2, 2]``.

**Friction.** The same μ (elliptic cone, ``condim`` 3: |f_t| ≤ μ f_n, Coulomb's circle as ours). MuJoCo's
friction is velocity-level (no anchor spring): its rows aim at a_ref = −B_t v_t (``solreffriction``,
B_t = 1/(2 h): half the slip velocity removed per step) with R_t = R / ``impratio``; ``impratio`` = 10⁴
makes R_t ≈ Â/100, so a sole below the friction limit creeps at ≈ f_t R_t / B_t (≈ 0.1 mm in 2 s standing
under a 20 N push) where ours holds at its anchor spring K_t. Beyond the limit both slide at μ f_n.

**Joints.** PD and feed-forward in one actuator per joint, evaluated at every substep inside
``mj_step(m, d, n)``: force = clamp(τ_ff + k_p (q* − q) − k_d θ̇, ±effort) (gain g = k_p, or 1 where k_p = 0,
ctrl = (k_p q* + τ_ff)/g, bias (0, −k_p, −k_d)), as ours. Integrator ``implicitfast``: the k_d term is
implicit, as our Euler's. The URDF limits are MuJoCo limit constraints mapped as the floor is, onto our
joint stops k_lim = I_j ω², d_lim = 2 ζ I_j ω (with ``dof_invweight0`` as Â).

**State.** ``states`` has our flat layout (``docs/simulator.md``): q = [x, y, z, qx, qy, qz, qw, θ] and
v = [v_pelvis (pelvis frame), ω_pelvis (pelvis frame), θ̇] (Pinocchio's free-flyer; MuJoCo's qpos has the
quaternion (w, x, y, z) and its free-joint qvel the linear velocity in the world frame: converted at the
boundary); the friction-anchor columns stay 0. Measurements (``dynamics.simulator.MEAS_*`` layout) are
taken at the state after each step (``mj_forward``), as ours.

**Divergence.** After each control step q and v must be finite with |v| ≤ ``simulation.max_speed`` and
MuJoCo must not have flagged a bad acceleration (it would reset the data silently): otherwise the robot
gets its last good state back and ``step`` returns True for it. **Determinism:** same inputs, same numbers
bit for bit (one ``MjData`` per robot, each stepped by one thread; with ``parallel`` the robots are split
in contiguous groups over ``os.cpu_count()`` threads, as ``mj_step`` releases the GIL); a robot's numbers do
not depend on the others in the batch, nor on ``parallel`` (tested).
"""

from __future__ import annotations

import dataclasses
import math
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

import dynamics as dyn
from dynamics.contact import FloorParams, contact_points_from_config
from dynamics.simulator import MEAS_COM, MEAS_FEET, MEAS_FZ, MEAS_ZMP, SimConfig

Array = NDArray[np.float64]
URDF = Path(__file__).resolve().parent.parent / "configs" / "rh1.urdf"
IMPEDANCE = 0.01  # d of every floor and joint-limit row (the O(d) error of the mapping)
IMPRATIO = 1.0e4  # friction rows' R_t = R / impratio


def _mujoco() -> Any:
    try:
        import mujoco
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise ImportError(
            "backend='mujoco' needs the mujoco package: pip install 'rh1-walk[mujoco]' (or pip install mujoco)"
        ) from exc
    return mujoco


def direct_solref(stiffness: float, damping: float, inv_weight: float, d: float = IMPEDANCE) -> tuple[float, float]:
    """MuJoCo's direct reference (−k, −b) for a constraint row that should push f = K δ − D v (module doc):
    k = K (1 − d) Â, b = D (1 − d) Â, with Â the row's ``diagApprox`` (a body's or dof's ``invweight0``)."""
    if not (stiffness > 0 and damping >= 0 and inv_weight > 0 and 0 < d < 1):
        raise ValueError(
            f"direct_solref: stiffness > 0, damping ≥ 0, inv_weight > 0 and 0 < d < 1 required, got "
            f"{stiffness!r}, {damping!r}, {inv_weight!r}, {d!r}"
        )
    return -stiffness * (1.0 - d) * inv_weight, -max(damping, 1e-12) * (1.0 - d) * inv_weight


class MujocoBatchSimulator:
    """N robots in MuJoCo (one ``MjData`` each, one shared ``MjModel``) with the API of
    :class:`dynamics.BatchSimulator` that :mod:`rh1_env` uses (module doc)."""

    backend = "mujoco"

    def __init__(
        self,
        num_robots: int,
        model: dyn.Model | None = None,
        *,
        config: str | Path | dict | SimConfig | None = None,
        dt: float | None = None,
        parallel: bool = True,
        urdf: str | Path | None = None,
    ) -> None:
        mujoco = _mujoco()
        self._mj = mujoco
        if int(num_robots) < 1:
            raise ValueError(f"num_robots must be ≥ 1, got {num_robots}")
        self.model = m = dyn.rh1_model() if model is None else model
        cfg = config if isinstance(config, SimConfig) else SimConfig.load(config)
        if dt is not None and not (0.0 < dt <= 0.1):
            raise ValueError(f"dt must be in (0, 0.1] s, got {dt!r}")
        if cfg.floor.model != "coulomb":
            raise ValueError(
                f"floor.model: the MuJoCo backend has Coulomb friction only, got {cfg.floor.model!r} "
                "(use model: coulomb, or backend 'ours')"
            )
        self.config = cfg
        self.dt = float(cfg.dt if dt is None else dt)
        self.integrator = "implicitfast"
        self.parallel = parallel
        self.contacts = contact_points_from_config(m, cfg.contacts)
        n, nq, nv, nj = int(num_robots), m.nq, m.nv, m.njoints
        self.num_robots = n
        self.state_size = nq + nv + 3 * self.contacts.count
        self.states = np.zeros((n, self.state_size))
        nf = len(self.contacts.frames)
        self.measurements = np.zeros((n, MEAS_FEET + 7 * nf))
        self.applied_torque = np.zeros((n, nj))
        self.time = np.zeros(n)
        self.push_wrench = np.zeros((n, m.nbodies, 6))
        self.push_time = np.zeros(n)
        self.status = np.zeros(n, dtype=np.int64)
        self._kp = np.zeros(nj)
        self._kd = np.zeros(nj)
        self._target = np.zeros((n, nj))
        self._tau = np.zeros((n, nj))
        self._build(urdf)
        self.set_pd_gains(0.0, 0.0)
        self.floor = cfg.floor
        self._apply_floor()
        self._data = [mujoco.MjData(self.mjmodel) for _ in range(n)]
        self._non_foot = np.zeros(n, dtype=bool)
        # for the recorder (rh1 view): every body's world pose (R row-major, p); the per-point floor force is
        # the contact_force property
        self._world = np.zeros((n, m.nbodies, 12))
        ours_of_mj = np.full(self.mjmodel.nbody, -1, dtype=np.int64)
        ours_of_mj[self._body_mj] = np.arange(m.nbodies)
        self._ours_of_mj = ours_of_mj
        self._points_of_body = [np.flatnonzero(self.contacts.body == b) for b in range(m.nbodies)]
        self._workers = min(os.cpu_count() or 1, n) if parallel else 1
        self._pool = ThreadPoolExecutor(self._workers) if self._workers > 1 else None
        self.reset()

    # -- model ------------------------------------------------------------------------------------
    def _build(self, urdf: str | Path | None) -> None:
        mujoco, m, cfg = self._mj, self.model, self.config
        path = Path(URDF if urdf is None else urdf)
        spec = mujoco.MjSpec.from_file(str(path))
        pelvis = spec.body(m.body_names[0])
        if pelvis is None:
            raise ValueError(f"{path}: no link {m.body_names[0]!r} (the floating base)")
        pelvis.add_freejoint()
        o = spec.option
        o.timestep = self.dt
        o.gravity = np.asarray(m.gravity, dtype=float)
        o.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        o.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
        o.impratio = IMPRATIO
        floor = spec.worldbody.add_geom()
        floor.name = "floor"
        floor.type = mujoco.mjtGeom.mjGEOM_PLANE
        floor.size = [0.0, 0.0, 1.0]
        floor.contype = floor.conaffinity = 0  # contacts through the explicit pairs only
        robot_geoms = [g for g in spec.geoms if g.name != "floor"]
        for i, g in enumerate(robot_geoms):
            g.contype = g.conaffinity = 0
            if not g.name:
                g.name = f"rh1_geom_{i}"
            p = spec.add_pair()
            p.geomname1, p.geomname2 = "floor", g.name
            p.condim = 3
        for name, effort in zip(m.joint_names, m.effort_limit, strict=True):
            a = spec.add_actuator()
            a.name = name
            a.target = name
            a.trntype = mujoco.mjtTrn.mjTRN_JOINT
            a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
            a.biastype = mujoco.mjtBias.mjBIAS_AFFINE
            a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            a.forcerange = [-float(effort), float(effort)]
            a.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        self.spec = spec
        self.mjmodel = mm = spec.compile()
        mj_obj = mujoco.mjtObj
        self._body_mj = np.array([mujoco.mj_name2id(mm, mj_obj.mjOBJ_BODY, b) for b in m.body_names])
        if np.any(self._body_mj < 0):
            raise ValueError(f"{path}: MuJoCo's model lacks bodies {np.array(m.body_names)[self._body_mj < 0]}")
        jid = [mujoco.mj_name2id(mm, mj_obj.mjOBJ_JOINT, j) for j in m.joint_names]
        self._qadr = np.array([mm.jnt_qposadr[j] for j in jid])
        self._vadr = np.array([mm.jnt_dofadr[j] for j in jid])
        if mm.nq != m.nq or mm.nv != m.nv or mm.nu != m.njoints:
            raise ValueError(f"MuJoCo model of {path}: nq {mm.nq}, nv {mm.nv}, nu {mm.nu}; ours {m.nq}, {m.nv}")
        self._floor_geom = mujoco.mj_name2id(mm, mj_obj.mjOBJ_GEOM, "floor")
        self._root = int(self._body_mj[0])
        # which foot (0, 1, … in contacts.frames order) each MuJoCo body is, −1 for the others
        self._foot_of_body = np.full(mm.nbody, -1, dtype=np.int64)
        nf = len(self.contacts.frames)
        self._sole = np.zeros((nf, 13))
        for k, name in enumerate(self.contacts.frames):
            fid = m.frame_id(name)
            b = int(m.frame_parent[fid])
            self._foot_of_body[self._body_mj[b]] = k
            T = m.frame_placement[fid]
            self._sole[k] = np.concatenate([[self._body_mj[b]], T[:3, :3].ravel(), T[:3, 3]])
        self._pair_body = np.array([mm.geom_bodyid[mm.pair_geom2[i]] for i in range(mm.npair)])
        # joint stops (our k_lim = I_j ω², d_lim = 2 ζ I_j ω, I_j = M_jj at home) as limit rows
        I_j = np.diag(dyn.crba(m, m.create_data(), m.neutral_configuration()))[6:]
        d = IMPEDANCE
        for j, jj in enumerate(jid):
            w = float(mm.dof_invweight0[self._vadr[j]])
            k_lim, d_lim = I_j[j] * cfg.limit_frequency**2, 2.0 * cfg.limit_damping_ratio * I_j[j] * cfg.limit_frequency
            if k_lim > 0:
                mm.jnt_solref[jj] = direct_solref(k_lim, d_lim, w, d)
                mm.jnt_solimp[jj] = [d, d, 0.001, 0.5, 2.0]
            else:
                mm.jnt_limited[jj] = 0

    def _apply_floor(self) -> None:
        """The floor's parameters onto the compiled model: every pair's solref/solimp/friction (module doc)."""
        mm, fl, d = self.mjmodel, self.floor, IMPEDANCE
        mm.geom_pos[self._floor_geom] = [0.0, 0.0, fl.height]
        for i in range(mm.npair):
            w = float(mm.body_invweight0[self._pair_body[i], 0])
            mm.pair_solref[i] = direct_solref(fl.stiffness, fl.damping, w, d)
            mm.pair_solimp[i] = [d, d, 0.001, 0.5, 2.0]
            mm.pair_solreffriction[i] = [-1.0, -d / (2.0 * self.dt)]  # B_t = −solreffriction[1]/d = 1/(2h)
            mm.pair_friction[i] = [fl.friction, fl.friction, 0.0, 0.0, 0.0]

    def set_floor(self, **fields: float | str) -> FloorParams:
        """Change floor parameters (``FloorParams`` fields) for every robot from the next step on."""
        floor = FloorParams.from_dict({**dataclasses.asdict(self.floor), **fields}, where="set_floor")
        if floor.model != "coulomb":
            raise ValueError(f"set_floor: model must be 'coulomb' on the MuJoCo backend, got {floor.model!r}")
        self.floor = floor
        self._apply_floor()
        return floor

    def set_pd_gains(self, kp: Array | float, kd: Array | float) -> None:
        """Joint PD gains (N·m/rad, N·m·s/rad), per joint or one for all; 0 disables PD."""
        nj = self.model.njoints
        kp = np.broadcast_to(np.asarray(kp, dtype=float), (nj,)).copy()
        kd = np.broadcast_to(np.asarray(kd, dtype=float), (nj,)).copy()
        if np.any(kp < 0) or np.any(kd < 0) or not (np.all(np.isfinite(kp)) and np.all(np.isfinite(kd))):
            raise ValueError("kp and kd must be finite and ≥ 0")
        self._kp, self._kd = kp, kd
        mm = self.mjmodel
        self._gain = np.where(kp > 0, kp, 1.0)
        mm.actuator_gainprm[:, :] = 0.0
        mm.actuator_gainprm[:, 0] = self._gain
        mm.actuator_biasprm[:, :] = 0.0
        mm.actuator_biasprm[:, 1] = -kp
        mm.actuator_biasprm[:, 2] = -kd

    # -- state conversion ----------------------------------------------------------------------------
    def _to_mujoco(self, r: int, q: Array, v: Array) -> None:
        d = self._data[r]
        d.qpos[:3] = q[:3]
        d.qpos[3] = q[6]
        d.qpos[4:7] = q[3:6]
        d.qpos[self._qadr] = q[7:]
        R = _quat_matrix(q[3:7])
        d.qvel[:3] = R @ v[:3]  # MuJoCo: world-frame linear velocity of the body origin
        d.qvel[3:6] = v[3:6]
        d.qvel[self._vadr] = v[6:]

    def _from_mujoco(self, r: int) -> None:
        d, m = self._data[r], self.model
        st = self.states[r]
        st[:3] = d.qpos[:3]
        st[3:6] = d.qpos[4:7]
        st[6] = d.qpos[3]
        st[7 : m.nq] = d.qpos[self._qadr]
        R = d.xmat[self._root].reshape(3, 3)
        v = st[m.nq : m.nq + m.nv]
        v[:3] = R.T @ d.qvel[:3]
        v[3:6] = d.qvel[3:6]
        v[6:] = d.qvel[self._vadr]

    @property
    def q(self) -> Array:
        return self.states[:, : self.model.nq]

    @property
    def v(self) -> Array:
        m = self.model
        return self.states[:, m.nq : m.nq + m.nv]

    def standing_configuration(self) -> Array:
        """Home posture, pelvis level, soles sunk to the static depth m g / (n K_f) (as ours)."""
        q = self.model.neutral_configuration()
        return self._on_floor(q)

    def _on_floor(self, q: Array) -> Array:
        m, cp = self.model, self.contacts
        data = m.create_data()
        dyn.forward_kinematics(m, data, q)
        z = min(
            (data.oMi[b] @ np.append(r, 1.0))[2] - rho for b, r, rho in zip(cp.body, cp.local, cp.radius, strict=True)
        )
        g = float(np.linalg.norm(m.gravity))
        q = np.array(q, dtype=float)
        q[2] -= z - self.floor.height + m.total_mass * g / (max(cp.n_sole, 1) * self.floor.stiffness)
        return q

    def reset(self, q: Array | None = None, v: Array | None = None) -> None:
        """Every robot to q (default: :meth:`standing_configuration`) and v (default 0)."""
        q = self.standing_configuration() if q is None else np.asarray(q, dtype=float)
        for k in range(self.num_robots):
            self.reset_robot(k, q, v)

    def reset_robot(self, k: int, q: Array, v: Array | None = None) -> None:
        """Robot k alone to (q, v); the others are untouched."""
        m, mujoco = self.model, self._mj
        q = np.array(q, dtype=float)
        v = np.zeros(m.nv) if v is None else np.asarray(v, dtype=float)
        if q.shape != (m.nq,) or v.shape != (m.nv,):
            raise ValueError(f"reset_robot: q must have shape ({m.nq},) and v ({m.nv},), got {q.shape}, {v.shape}")
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
            raise ValueError("reset_robot: q and v must be finite")
        q[3:7] /= np.linalg.norm(q[3:7])
        d = self._data[k]
        mujoco.mj_resetData(self.mjmodel, d)
        self._to_mujoco(k, q, v)
        d.ctrl[:] = self._kp * q[7:] / self._gain
        self.time[k] = 0.0
        self.push_wrench[k] = 0.0
        self.push_time[k] = 0.0
        self.status[k] = 0
        self.states[k] = 0.0
        self._target[k] = q[7:]
        self._tau[k] = 0.0
        mujoco.mj_forward(self.mjmodel, d)
        self._report(k)

    def reset_robot_on_floor(self, k: int, q: Array, v: Array | None = None) -> Array:
        """Robot k to (q, v), its base height changed so that its lowest contact point sinks the static depth
        m g / (n_sole K_f) into the floor (as ours); returns that q."""
        q = self._on_floor(np.asarray(q, dtype=float))
        self.reset_robot(k, q, v)
        return q

    # the same bookkeeping as ours (a world-frame wrench per body, held for its duration); the substeps put it
    # on ``xfrc_applied`` while ``push_time`` lasts
    push = dyn.BatchSimulator.push

    # -- stepping --------------------------------------------------------------------------------------
    def _joint_sequence(self, x: Array | None, name: str, n_substeps: int, held: Array) -> Array:
        N, nj = self.num_robots, self.model.njoints
        if x is None:
            return held[None]
        a = np.asarray(x, dtype=float)
        if a.ndim == 3:
            if a.shape[1:] != (N, nj) or not 1 <= a.shape[0] <= n_substeps:
                raise ValueError(
                    f"{name} as a sequence must have shape (K, {N}, {nj}) with 1 ≤ K ≤ n_substeps, got {a.shape}"
                )
        elif a.shape == (nj,) or a.shape == (N, nj):
            a = np.broadcast_to(a, (N, nj))[None]
        else:
            raise ValueError(f"{name} must have shape ({N}, {nj}), ({nj},) or (K, {N}, {nj}), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} contains NaN or inf")
        return a

    def step(self, tau: Array | None = None, n_substeps: int = 1, q_target: Array | None = None) -> NDArray:
        """Advance every robot by n_substeps × dt (the arguments of :meth:`dynamics.BatchSimulator.step`:
        chunk c of a (K, N, njoints) sequence drives substeps [c·n/K, (c+1)·n/K)). Returns the divergence
        flags (those robots keep their last good state)."""
        n = int(n_substeps)
        if n < 1:
            raise ValueError(f"n_substeps must be ≥ 1, got {n_substeps}")
        tau_seq = self._joint_sequence(tau, "tau", n, self._tau)
        tgt_seq = self._joint_sequence(q_target, "q_target", n, self._target)
        K = max(tau_seq.shape[0], tgt_seq.shape[0])
        if tau_seq.shape[0] not in (1, K) or tgt_seq.shape[0] not in (1, K):
            raise ValueError(
                f"tau and q_target sequences must have the same length, got {tau_seq.shape[0]}, {tgt_seq.shape[0]}"
            )
        self._tau = tau_seq[-1].copy()
        self._target = tgt_seq[-1].copy()
        bounds = [c * n // K for c in range(K + 1)]
        diverged = np.zeros(self.num_robots, dtype=bool)
        if self._pool is None:
            for r in range(self.num_robots):
                diverged[r] = self._advance(r, tau_seq, tgt_seq, bounds, n)
        else:  # robots in contiguous groups, one thread each (mj_step releases the GIL)
            groups = np.array_split(np.arange(self.num_robots), self._workers)
            for g, flags in zip(
                groups,
                self._pool.map(lambda g: [self._advance(int(r), tau_seq, tgt_seq, bounds, n) for r in g], groups),
                strict=True,
            ):
                diverged[g] = flags
        return diverged

    def _advance(self, r: int, tau_seq: Array, tgt_seq: Array, bounds: list[int], n: int) -> bool:
        """Robot r through the substeps of one :meth:`step`; True if it diverged (its state is restored)."""
        mujoco, mm = self._mj, self.mjmodel
        K = len(bounds) - 1
        bad = mujoco.mjtWarning.mjWARN_BADQACC
        d = self._data[r]
        saved = (d.qpos.copy(), d.qvel.copy(), d.qacc_warmstart.copy(), d.time)
        warn0 = d.warning[bad].number
        for c in range(K):
            tc = tau_seq[c if tau_seq.shape[0] > 1 else 0, r]
            qc = tgt_seq[c if tgt_seq.shape[0] > 1 else 0, r]
            d.ctrl[:] = (self._kp * qc + tc) / self._gain
            left = bounds[c + 1] - bounds[c]
            while left > 0:
                if self.push_time[r] > 0.0:
                    k = min(left, _substeps_while_positive(self.push_time[r], self.dt))
                    d.xfrc_applied[self._body_mj] = self.push_wrench[r]
                    mujoco.mj_step(mm, d, k)
                    self.push_time[r] = _decrement(self.push_time[r], self.dt, k)
                    if self.push_time[r] <= 0.0:
                        d.xfrc_applied[:] = 0.0
                else:
                    k = left
                    mujoco.mj_step(mm, d, k)
                left -= k
        self.time[r] += n * self.dt
        ok = (
            d.warning[bad].number == warn0
            and np.all(np.isfinite(d.qpos))
            and np.all(np.isfinite(d.qvel))
            and np.max(np.abs(d.qvel)) <= self.config.max_speed
        )
        if not ok:
            d.qpos[:], d.qvel[:], d.qacc_warmstart[:], d.time = saved
            self.status[r] = 6  # dynamics.simulator.SIM_DIVERGED
        mujoco.mj_forward(mm, d)
        self._report(r)
        return not ok

    # -- measurements ---------------------------------------------------------------------------------------
    def _report(self, r: int) -> None:
        """State and measurements of robot r at its current MuJoCo state (after ``mj_forward``)."""
        mm, d = self.mjmodel, self._data[r]
        self._from_mujoco(r)
        self.applied_torque[r] = d.actuator_force
        world = self._world[r]
        world[:, :9] = d.xmat[self._body_mj]
        world[:, 9:] = d.xpos[self._body_mj]
        out = self.measurements[r]
        out[:] = 0.0
        out[MEAS_COM : MEAS_COM + 3] = d.subtree_com[self._root]
        con = d.contact
        self._non_foot[r] = _contact_sums(
            d.ncon,
            np.ascontiguousarray(con.frame),
            np.ascontiguousarray(con.pos),
            np.ascontiguousarray(con.geom2),
            np.ascontiguousarray(con.efc_address),
            d.efc_force,
            mm.geom_bodyid,
            self._foot_of_body,
            out,
        )
        nf = self._sole.shape[0]
        o = MEAS_FEET + 3 * nf
        for f in range(nf):
            T = self._sole[f]
            b = int(T[0])
            R = d.xmat[b].reshape(3, 3)
            out[o + 4 * f : o + 4 * f + 3] = R @ T[10:13] + d.xpos[b]
            c = R @ T[1:10].reshape(3, 3)[:, 0]
            out[o + 4 * f + 3] = math.atan2(c[1], c[0])

    @property
    def contact_force(self) -> Array:
        """Each MuJoCo contact's floor force (world frame) given to the nearest of our contact points on its
        body: (N, points, 3), for the recorder (``rh1 view``). Computed on access from the robots' current
        MuJoCo data (the state of the last step), so stepping without a recorder does not pay for it."""
        mujoco, mm = self._mj, self.mjmodel
        cf = np.zeros((self.num_robots, self.contacts.count, 3))
        f6 = np.zeros(6)
        for r, d in enumerate(self._data):
            world = self._world[r]
            for i in range(d.ncon):
                con = d.contact[i]
                mujoco.mj_contactForce(mm, d, i, f6)
                fw = con.frame.reshape(3, 3).T @ f6[:3]  # on geom2 (the robot), world frame
                if fw[2] <= 0.0:
                    continue
                ours = self._ours_of_mj[mm.geom_bodyid[con.geom2]]
                pts = self._points_of_body[ours]
                if len(pts):
                    W = world[ours]
                    P = self.contacts.local[pts] @ W[:9].reshape(3, 3).T + W[9:]
                    P[:, 2] -= self.contacts.radius[pts]
                    cf[r, pts[np.argmin(np.sum((P - con.pos) ** 2, axis=1))]] += fw
        return cf

    def foot_forces(self) -> Array:
        """Total floor force on each foot, world frame: (N, nfeet, 3)."""
        nf = self._sole.shape[0]
        return self.measurements[:, MEAS_FEET : MEAS_FEET + 3 * nf].reshape(self.num_robots, nf, 3)

    def sole_poses(self) -> Array:
        """Each sole frame's (x, y, z, yaw) in the world: (N, nfeet, 4)."""
        nf = self._sole.shape[0]
        return self.measurements[:, MEAS_FEET + 3 * nf :].reshape(self.num_robots, nf, 4)

    def com(self) -> Array:
        """Whole-body COG in the world: (N, 3)."""
        return self.measurements[:, MEAS_COM : MEAS_COM + 3]

    def zmp(self) -> Array:
        """Centre of pressure Σ f_z p / Σ f_z over MuJoCo's contact points (N, 3); zeros off the floor."""
        return self.measurements[:, MEAS_ZMP : MEAS_ZMP + 3]

    def in_contact(self) -> NDArray:
        return self.measurements[:, MEAS_FZ] > 0.0

    def non_foot_contact(self) -> NDArray:
        """True for robots where a link other than the feet pushes on the floor."""
        return self._non_foot.copy()

    def contact_count(self, robot: int = 0) -> int:
        """MuJoCo's active contacts of one robot (for the checks)."""
        return int(self._data[robot].ncon)


@njit(cache=True, nogil=True)
def _contact_sums(
    ncon: int,
    frame: Array,
    pos: Array,
    geom2: NDArray,
    efc_address: NDArray,
    efc_force: Array,
    geom_bodyid: NDArray,
    foot_of_body: NDArray,
    out: Array,
) -> bool:
    """Σ f_z, the centre of pressure Σ f_z p / Σ f_z and each foot's total floor force over MuJoCo's contacts,
    into ``out`` (``dynamics.simulator.MEAS_*`` layout); True if a body other than the feet pushes on the floor.

    A contact's force in its frame is ``efc_force[efc_address : efc_address + 3]`` (what ``mj_contactForce``
    copies for an elliptic cone, condim 3), turned into the world frame on geom2 (the robot) by the contact
    frame's transpose, f_w = Fᵀ f, summed in the order of the Python loop it replaces (bit for bit)."""
    fz_sum = 0.0
    zx = 0.0
    zy = 0.0
    zz = 0.0
    non_foot = False
    for i in range(ncon):
        a = efc_address[i]
        if a < 0:  # excluded contact: no force
            continue
        f0 = efc_force[a]
        f1 = efc_force[a + 1]
        f2 = efc_force[a + 2]
        w0 = frame[i, 0] * f0 + frame[i, 3] * f1 + frame[i, 6] * f2
        w1 = frame[i, 1] * f0 + frame[i, 4] * f1 + frame[i, 7] * f2
        w2 = frame[i, 2] * f0 + frame[i, 5] * f1 + frame[i, 8] * f2
        if w2 <= 0.0:
            continue
        fz_sum += w2
        zx += w2 * pos[i, 0]
        zy += w2 * pos[i, 1]
        zz += w2 * pos[i, 2]
        foot = foot_of_body[geom_bodyid[geom2[i]]]
        if foot >= 0:
            k = MEAS_FEET + 3 * foot
            out[k] += w0
            out[k + 1] += w1
            out[k + 2] += w2
        else:
            non_foot = True
    out[MEAS_FZ] = fz_sum
    if fz_sum > 0.0:
        out[MEAS_ZMP] = zx / fz_sum
        out[MEAS_ZMP + 1] = zy / fz_sum
        out[MEAS_ZMP + 2] = zz / fz_sum
    return non_foot


def _quat_matrix(q: Array) -> Array:
    """Rotation matrix of the unit quaternion (x, y, z, w) (Murray–Li–Sastry eq. 2.48 in Hamilton order)."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _substeps_while_positive(t: float, dt: float) -> int:
    """How many substeps a push with ``t`` seconds left acts: ours applies it while t > 0, then t −= dt."""
    k = 0
    while t > 0.0:
        t -= dt
        k += 1
    return k


def _decrement(t: float, dt: float, k: int) -> float:
    for _ in range(k):
        t -= dt
    return t


__all__ = ["IMPEDANCE", "IMPRATIO", "MujocoBatchSimulator", "direct_solref"]
