"""The simulator: floating-base Rh-1 on a spring-damper floor, stepped in compiled code.

Each substep is MuJoCo's staged pipeline, all inside one compiled call for the
whole ``step`` (and, for :class:`BatchSimulator`, for all robots at once):

    positions & velocities (ABA pass 1)  →  world poses  →  contact forces (paper §IV-B)
    →  push wrench  →  joint torques (feed-forward + PD, clamped at the URDF effort)
    →  accelerations (ABA passes 2–3)  →  integration on SE(3) (Euler or RK4)

The flat state
--------------
``state = [q (nq) | v (nv) | anchors (2·nc) | touching (nc)]``, nc contact points:
q and v in Pinocchio's free-flyer layout (``docs/dynamics.md``), then each contact
point's friction anchor (x, y) on the floor and a 1/0 flag that it is touching
(:mod:`dynamics.contact`). ``Simulator.q``/``.v`` are views of it.

Integrators
-----------
``euler``: semi-implicit Euler, v' = v + h a, q' = q ⊕ h v'. Joint damping (the PD's
k_d and the URDF's ``damping``) is taken implicitly, as MuJoCo's implicit
integrator does: h·k_d is added to the joint's inertia in the ABA (M + h K_d),
which keeps stiff PD gains stable at h = 1 ms. ``rk4``: Runge–Kutta 4 (RKMK on the
base, :mod:`dynamics.integrators`), explicit in everything.

The compiled kernels are in :mod:`dynamics.sim_kernels` (their names are re-exported here, so every
``dynamics.simulator.X`` keeps working); this module is the Python API that owns the arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ._spatial import W_V
from .contact import SIM_YAML, ConfigError, ContactPoints, FloorParams, as_number, contact_points_from_config, load_yaml
from .crba import crba
from .kinematics import forward_kinematics
from .lagrangian import potential_energy
from .lanes import LC, pack_params, program_for
from .model import Model, rh1_model
from .sim_kernels import (  # noqa: F401  (the kernels' names, re-exported: dynamics.simulator.X still works)
    INTEGRATORS,
    JP_COLS,
    JP_DAMPING,
    JP_DLIM,
    JP_EFFORT,
    JP_KD,
    JP_KLIM,
    JP_KP,
    JP_LOWER,
    JP_UPPER,
    MEAS_COM,
    MEAS_FEET,
    MEAS_FZ,
    MEAS_ZMP,
    SIM_DIVERGED,
    SIM_OK,
    SIM_SINGULAR,
    _acceleration,
    _healthy,
    contact_wrenches,
    joint_torques,
    measure,
    push_wrenches,
    report_all,
    report_robot,
    simulate_parallel,
    simulate_robot,
    simulate_serial,
    velocity_pass,
    world_poses,
)

Array = NDArray[np.float64]


class SimulationDiverged(RuntimeError):
    """The state became non-finite or exploded; the simulator keeps the last good state."""


# ---------------------------------------------------------------------------
# Python API


@dataclass(frozen=True)
class SimConfig:
    """Everything a simulator needs besides the model (``configs/sim.yaml``)."""

    floor: FloorParams
    contacts: dict
    dt: float = 1e-3
    integrator: str = "euler"
    max_speed: float = 1e3
    limit_frequency: float = 100.0  # joint stops: ω, rad/s (k_lim = I_j ω², d_lim = 2 ζ I_j ω)
    limit_damping_ratio: float = 0.7  # ζ

    @classmethod
    def load(cls, source: str | Path | dict | None = None) -> SimConfig:
        """From a YAML file, a dict of the same shape, or the bundled ``configs/sim.yaml``."""
        data = load_yaml(SIM_YAML if source is None else source) if not isinstance(source, dict) else source
        unknown = set(data) - {"floor", "contacts", "simulation"}
        if unknown:
            raise ConfigError(f"unknown section(s) {sorted(unknown)}; known: floor, contacts, simulation")
        floor = FloorParams.from_dict(data.get("floor", {}))
        contacts = data.get("contacts", {"frames": ["l_sole", "r_sole"], "grid": [2, 2]})
        sim = data.get("simulation", {})
        if not isinstance(sim, dict):
            raise ConfigError("simulation must be a mapping")
        unknown = set(sim) - {"dt", "integrator", "max_speed", "limit_frequency", "limit_damping_ratio"}
        if unknown:
            raise ConfigError(f"simulation: unknown field(s) {sorted(unknown)}")
        dt = as_number(sim.get("dt", 1e-3), "simulation.dt")
        if not (0.0 < dt <= 0.1):
            raise ConfigError(f"simulation.dt must be a number in (0, 0.1] s, got {dt!r}")
        integrator = sim.get("integrator", "euler")
        if integrator not in INTEGRATORS:
            raise ConfigError(f"simulation.integrator must be one of {sorted(INTEGRATORS)}, got {integrator!r}")
        max_speed = as_number(sim.get("max_speed", 1e3), "simulation.max_speed")
        if not max_speed > 0:
            raise ConfigError(f"simulation.max_speed must be a positive number, got {max_speed!r}")
        lim_k = as_number(sim.get("limit_frequency", 100.0), "simulation.limit_frequency")
        lim_d = as_number(sim.get("limit_damping_ratio", 0.7), "simulation.limit_damping_ratio")
        if lim_k < 0 or lim_d < 0:
            raise ConfigError("simulation.limit_frequency and simulation.limit_damping_ratio must be ≥ 0")
        return cls(floor, contacts, float(dt), integrator, float(max_speed), lim_k, lim_d)


class BatchSimulator:
    """N robots of one model stepped together: one compiled call (``prange`` over robots).

    ``states`` is (N, state_size), each row the flat state of the module doc. Robot k
    of a batch gives bit for bit the numbers of a single :class:`Simulator` with
    the same inputs. A robot whose state diverges keeps its last good state and is
    flagged in the array :meth:`step` returns.

    With the Euler integrator and ``simd=True`` (the default) the substeps run in the
    generated lane kernels of :mod:`dynamics.lanes`: eight robots per block in SIMD
    lanes, blocks across cores (``prange``), compiled once per model and contact set
    (then cached on disk; a batch of one robot gets the program without lane loops, which
    compiles in half the time). ``simd=False`` (and RK4) runs the scalar
    kernels of this module, one robot per loop iteration; the two agree to rounding.
    """

    def __init__(
        self,
        num_robots: int,
        model: Model | None = None,
        *,
        config: str | Path | dict | SimConfig | None = None,
        dt: float | None = None,
        integrator: str | None = None,
        parallel: bool = True,
        simd: bool = True,
    ) -> None:
        if int(num_robots) < 1:
            raise ValueError(f"num_robots must be ≥ 1, got {num_robots}")
        self.model = rh1_model() if model is None else model
        cfg = config if isinstance(config, SimConfig) else SimConfig.load(config)
        if integrator is not None and integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {sorted(INTEGRATORS)}, got {integrator!r}")
        if dt is not None and not (0.0 < dt <= 0.1):
            raise ValueError(f"dt must be in (0, 0.1] s, got {dt!r}")
        self.config = cfg
        self.dt = float(cfg.dt if dt is None else dt)
        self.integrator = cfg.integrator if integrator is None else integrator
        self.floor = cfg.floor
        self._floor = cfg.floor.packed()
        self.contacts: ContactPoints = contact_points_from_config(self.model, cfg.contacts)
        self.parallel = parallel
        m = self.model
        n, nb, nq, nv, nc, nj = int(num_robots), m.nbodies, m.nq, m.nv, self.contacts.count, m.njoints
        self.num_robots = n
        self.state_size = nq + nv + 3 * nc
        self.states = np.zeros((n, self.state_size))
        self.jparams = np.zeros((nj, JP_COLS))
        self.jparams[:, JP_EFFORT] = m.effort_limit
        self.jparams[:, JP_DAMPING] = m.damping
        self.jparams[:, JP_LOWER] = m.q_lower
        self.jparams[:, JP_UPPER] = m.q_upper
        self.tau_ff = np.zeros((n, nj))
        self.q_target = np.zeros((n, nj))
        self.push_wrench = np.zeros((n, nb, 6))
        self.push_time = np.zeros(n)
        self.time = np.zeros(n)
        self.status = np.zeros(n, dtype=np.int64)
        self._work = np.zeros((n, nb, 30))
        self._ab = np.zeros((n, nb, 56))
        self._scratch = np.zeros((n, 84))
        self._world = np.zeros((n, nb, 12))
        self._fext = np.zeros((n, nb, 6))
        self._tau = np.zeros((n, nv))
        self._armature = np.zeros((n, nb))
        self.applied_torque = np.zeros((n, nj))
        self.contact_force = np.zeros((n, nc, 3))
        self._kbuf = np.zeros((n, 11, nv))
        self._qbuf = np.zeros((n, 2, nq))
        cp = self.contacts
        self._groups = np.ascontiguousarray(np.stack([cp.group_body, cp.group_start[:-1], cp.group_start[1:]], 1))
        self._group_sphere = np.ascontiguousarray(np.hstack([cp.group_center, cp.group_radius[:, None]]))
        self._cp_local = np.ascontiguousarray(np.hstack([cp.local, cp.radius[:, None]]))
        self._cp_foot = np.ascontiguousarray(cp.foot)
        nf = len(cp.frames)
        self._foot_frames = np.zeros((nf, 13))
        for k, name in enumerate(cp.frames):
            fid = m.frame_id(name)
            T = m.frame_placement[fid]
            self._foot_frames[k] = np.concatenate([[m.frame_parent[fid]], T[:3, :3].ravel(), T[:3, 3]])
        self.simd = bool(simd)
        self._lanes = None  # generated Euler kernels, linked at the first Euler step
        if self.integrator == "euler" and self.simd:
            # a first run: their worker processes compile while this process goes on (lanes.load_program)
            program_for(m, self._groups, self._group_sphere, self._cp_local, self._cp_foot, single=n == 1, wait=False)
        # Joint stops tuned per joint from its apparent inertia I_j = M_jj at home (the
        # composite inertia of its subtree about its axis): natural frequency ω, ratio ζ.
        I_j = np.diag(crba(m, m.create_data(), m.neutral_configuration()))[6:]
        self.jparams[:, JP_KLIM] = I_j * cfg.limit_frequency**2
        self.jparams[:, JP_DLIM] = 2.0 * cfg.limit_damping_ratio * I_j * cfg.limit_frequency
        # Per-robot measurements at the reported state (MEAS_* layout), written by every step.
        self.measurements = np.zeros((n, MEAS_FEET + 7 * nf))
        self.reset()

    # -- state ----------------------------------------------------------------
    @property
    def q(self) -> Array:
        return self.states[:, : self.model.nq]

    @property
    def v(self) -> Array:
        m = self.model
        return self.states[:, m.nq : m.nq + m.nv]

    def standing_configuration(self) -> Array:
        """Home posture, pelvis level, soles sunk to the static depth m g / (n K_f)."""
        m = self.model
        q = m.neutral_configuration()
        if self.contacts.count == 0:
            return q
        data = m.create_data()
        forward_kinematics(m, data, q)
        cp = self.contacts
        z = [(data.oMi[b] @ np.append(r, 1.0))[2] - rho for b, r, rho in zip(cp.body, cp.local, cp.radius, strict=True)]
        n_low = int(np.sum(np.isclose(z, min(z), atol=1e-9)))
        sink = m.total_mass * float(np.linalg.norm(m.gravity)) / (n_low * self.floor.stiffness)
        q[2] = self.floor.height - min(z) - sink
        return q

    def reset(self, q: Array | None = None, v: Array | None = None) -> None:
        """Every robot to q (default: :meth:`standing_configuration`) and v (default 0)."""
        m = self.model
        q = self.standing_configuration() if q is None else np.asarray(q, dtype=float)
        v = np.zeros(m.nv) if v is None else np.asarray(v, dtype=float)
        q = np.broadcast_to(q, (self.num_robots, m.nq))
        v = np.broadcast_to(v, (self.num_robots, m.nv))
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
            raise ValueError("reset: q and v must be finite")
        self.states[:] = 0.0
        self.states[:, : m.nq] = q
        self.states[:, 3:7] /= np.linalg.norm(self.states[:, 3:7], axis=1, keepdims=True)
        self.states[:, m.nq : m.nq + m.nv] = v
        self.time[:] = 0.0
        self.push_wrench[:] = 0.0
        self.push_time[:] = 0.0
        self.status[:] = SIM_OK
        self.tau_ff[:] = 0.0
        self.q_target[:] = self.states[:, 7 : m.nq]
        self._report_contacts()

    def reset_robot(self, k: int, q: Array, v: Array | None = None) -> None:
        """Robot k alone to (q, v); the others are untouched."""
        m = self.model
        q = np.asarray(q, dtype=float)
        v = np.zeros(m.nv) if v is None else np.asarray(v, dtype=float)
        if q.shape != (m.nq,) or v.shape != (m.nv,):
            raise ValueError(f"reset_robot: q must have shape ({m.nq},) and v ({m.nv},), got {q.shape}, {v.shape}")
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
            raise ValueError("reset_robot: q and v must be finite")
        self.states[k] = 0.0
        self.states[k, : m.nq] = q
        self.states[k, 3:7] /= np.linalg.norm(self.states[k, 3:7])
        self.states[k, m.nq : m.nq + m.nv] = v
        self.time[k] = 0.0
        self.push_wrench[k] = 0.0
        self.push_time[k] = 0.0
        self.tau_ff[k] = 0.0
        self.q_target[k] = self.states[k, 7 : m.nq]
        self._report_contacts(k)
        self.status[k] = SIM_OK

    def reset_robot_on_floor(self, k: int, q: Array, v: Array | None = None) -> Array:
        """Robot k to (q, v) with its base height changed so that its lowest contact point sinks the
        static depth m g / (n_sole K_f) into the floor (standing on its soles); returns that q."""
        q = np.array(q, dtype=float)
        self.reset_robot(k, q, v)
        z = self.contact_positions(k)[:, 2].min()
        g = float(np.linalg.norm(self.model.gravity))
        q[2] -= (
            z - self.floor.height + self.model.total_mass * g / (max(self.contacts.n_sole, 1) * self.floor.stiffness)
        )
        self.reset_robot(k, q, v)
        return q

    def set_floor(self, **fields: float | str) -> FloorParams:
        """Change floor parameters (``FloorParams`` fields: stiffness, damping, friction, …) for every
        robot from the next step on; validated as the YAML is. Returns the new parameters."""
        import dataclasses

        self.floor = FloorParams.from_dict({**dataclasses.asdict(self.floor), **fields}, where="set_floor")
        self._floor = self.floor.packed()
        return self.floor

    def set_pd_gains(self, kp: Array | float, kd: Array | float) -> None:
        """Joint PD gains (N·m/rad, N·m·s/rad), per joint or one for all; 0 disables PD."""
        kp = np.broadcast_to(np.asarray(kp, dtype=float), (self.model.njoints,))
        kd = np.broadcast_to(np.asarray(kd, dtype=float), (self.model.njoints,))
        if np.any(kp < 0) or np.any(kd < 0) or not (np.all(np.isfinite(kp)) and np.all(np.isfinite(kd))):
            raise ValueError("kp and kd must be finite and ≥ 0")
        self.jparams[:, JP_KP] = kp
        self.jparams[:, JP_KD] = kd

    def push(
        self,
        body: str | int,
        force: Array,
        torque: Array = (0.0, 0.0, 0.0),
        duration: float = 0.1,
        robots: slice | NDArray | None = None,
    ) -> None:
        """Apply a world-frame force (and torque) at a link's COG for ``duration`` seconds."""
        b = self.model.body_id(body) if isinstance(body, str) else int(body)
        w = np.concatenate([np.asarray(force, dtype=float), np.asarray(torque, dtype=float)])
        if w.shape != (6,) or not np.all(np.isfinite(w)):
            raise ValueError("push: force and torque must be 3 finite numbers each")
        if not duration > 0:
            raise ValueError(f"push: duration must be > 0, got {duration!r}")
        sel = slice(None) if robots is None else robots
        self.push_wrench[sel] = 0.0
        self.push_wrench[sel, b] = w
        self.push_time[sel] = duration

    # -- stepping ---------------------------------------------------------------
    def _check_joint_array(self, x, name: str) -> Array:
        a = np.asarray(x, dtype=float)
        shape = (self.num_robots, self.model.njoints)
        if a.shape == (self.model.njoints,):
            a = np.broadcast_to(a, shape)
        if a.shape != shape:
            raise ValueError(f"{name} must have shape {shape} or ({self.model.njoints},), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} contains NaN or inf")
        return a

    def _check_sequence(self, x, name: str, n_substeps: int) -> Array:
        a = np.ascontiguousarray(x, dtype=float)
        K = a.shape[0]
        if a.shape[1:] != (self.num_robots, self.model.njoints) or not 1 <= K <= n_substeps:
            raise ValueError(
                f"{name} as a sequence must have shape (K, {self.num_robots}, {self.model.njoints}) "
                f"with 1 ≤ K ≤ n_substeps, got {a.shape}"
            )
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} contains NaN or inf")
        return a

    def step(self, tau: Array | None = None, n_substeps: int = 1, q_target: Array | None = None) -> NDArray:
        """Advance every robot by n_substeps × dt.

        ``tau`` (N × njoints, or njoints for all): feed-forward joint torques, held over
        the substeps; ``q_target``: PD targets (used where the PD gains are nonzero). Either may
        also be a sequence (K, N, njoints): chunk c drives substeps [c·n/K, (c+1)·n/K), so a
        control step can follow a reference between its samples in one compiled call.
        Torques are clamped at the URDF effort limits. Returns a bool array, True for
        robots that diverged this step (they keep their last good state).
        """
        if int(n_substeps) < 1:
            raise ValueError(f"n_substeps must be ≥ 1, got {n_substeps}")
        tau_seq = target_seq = None
        if tau is not None:
            if np.ndim(tau) == 3:
                tau_seq = self._check_sequence(tau, "tau", n_substeps)
                self.tau_ff[:] = tau_seq[-1]
            else:
                self.tau_ff[:] = self._check_joint_array(tau, "tau")
        if q_target is not None:
            if np.ndim(q_target) == 3:
                target_seq = self._check_sequence(q_target, "q_target", n_substeps)
                self.q_target[:] = target_seq[-1]
            else:
                self.q_target[:] = self._check_joint_array(q_target, "q_target")
        if tau_seq is None:
            tau_seq = self.tau_ff[None] if target_seq is None else np.broadcast_to(self.tau_ff, target_seq.shape).copy()
        if target_seq is None:
            target_seq = (
                np.broadcast_to(self.q_target, tau_seq.shape).copy() if tau_seq.shape[0] > 1 else self.q_target[None]
            )
        if tau_seq.shape != target_seq.shape:
            raise ValueError(
                f"tau and q_target sequences must have the same shape, got {tau_seq.shape}, {target_seq.shape}"
            )
        m = self.model
        if self.integrator == "euler" and self.simd:
            self._step_lanes(tau_seq, target_seq, int(n_substeps))
            return self.status != SIM_OK
        run = simulate_parallel if self.parallel and self.num_robots > 1 else simulate_serial
        run(
            m.topology,
            m.body_kin,
            m.gravity,
            self._groups,
            self._group_sphere,
            self._cp_local,
            self._floor,
            self.jparams,
            INTEGRATORS[self.integrator],
            self.dt,
            int(n_substeps),
            self.config.max_speed,
            self.states,
            tau_seq,
            target_seq,
            self.push_wrench,
            self.push_time,
            self.time,
            self._work,
            self._ab,
            self._scratch,
            self._world,
            self._fext,
            self._tau,
            self._armature,
            self.applied_torque,
            self.contact_force,
            self._kbuf,
            self._qbuf,
            self.status,
            self._cp_foot,
            self._foot_frames,
            self.measurements,
        )
        return self.status != SIM_OK

    def _lane_kernels(self):
        """The generated SIMD substep module for this model and contact set (:mod:`dynamics.lanes`)."""
        if self._lanes is None:
            self._lanes, n_slots = program_for(
                self.model, self._groups, self._group_sphere, self._cp_local, self._cp_foot, single=self.num_robots == 1
            )
            self._lane_work = np.zeros(((self.num_robots + LC - 1) // LC, n_slots * LC))
        return self._lanes

    def _step_lanes(self, tau_seq: Array, target_seq: Array, n_substeps: int) -> None:
        """Euler substeps in the lane kernels (LC robots per block, blocks in parallel), then the reports."""
        mod = self._lane_kernels()
        ws = self._lane_work
        P = pack_params(self.dt, self.config.max_speed, self._floor, self.jparams)
        args = (
            ws,
            P,
            n_substeps,
            self.states,
            tau_seq,
            target_seq,
            self.push_wrench,
            self.push_time,
            self.time,
            self.applied_torque,
            self.status,
        )
        if ws.shape[0] == 1:  # one block: run_block itself (compiling run_serial would re-link the program)
            mod.run_block(0, *args)
        elif self.parallel:
            mod.run_parallel(*args)
        else:
            mod.run_serial(*args)
        if self.num_robots == 1:
            self._report_one(0)
        else:
            report_all(*self._report_args())

    def _report_contacts(self, robot: int | None = None) -> None:
        """Contact forces and measurements at the current states (of one robot, or all) without stepping."""
        for r in range(self.num_robots) if robot is None else (int(robot),):
            self._report_one(r)

    def _report_args(self) -> tuple:
        m = self.model
        return (
            m.topology,
            m.body_kin,
            self._groups,
            self._group_sphere,
            self._cp_local,
            self._floor,
            self.states,
            self._work,
            self._world,
            self._fext,
            self.contact_force,
            self._cp_foot,
            self._foot_frames,
            self.measurements,
        )

    def _report_one(self, r: int) -> None:
        report_robot(r, *self._report_args())

    # -- measurements -------------------------------------------------------------
    def foot_forces(self) -> Array:
        """Total floor force on each foot, world frame: (N, nfeet, 3)."""
        nf = len(self.contacts.frames)
        return self.measurements[:, MEAS_FEET : MEAS_FEET + 3 * nf].reshape(self.num_robots, nf, 3)

    def sole_poses(self) -> Array:
        """Each sole frame's (x, y, z, yaw) in the world: (N, nfeet, 4)."""
        nf = len(self.contacts.frames)
        return self.measurements[:, MEAS_FEET + 3 * nf :].reshape(self.num_robots, nf, 4)

    def com(self) -> Array:
        """Whole-body COG in the world: (N, 3)."""
        return self.measurements[:, MEAS_COM : MEAS_COM + 3]

    def contact_positions(self, robot: int | None = None) -> Array:
        """World positions of the lowest point of every contact sphere, current states: (N, nc, 3),
        or (nc, 3) of one robot."""
        body = self.contacts.body
        world = self._world if robot is None else self._world[int(robot)][None]
        R = world[:, body, :9].reshape(world.shape[0], -1, 3, 3)
        p = world[:, body, 9:12]
        out = np.einsum("nkij,kj->nki", R, self.contacts.local) + p
        out[:, :, 2] -= self.contacts.radius
        return out if robot is None else out[0]

    def non_foot_contact(self) -> NDArray:
        """True for robots where a link other than the feet touches the floor."""
        return (self.contact_force[:, self.contacts.foot < 0, 2] > 0.0).any(axis=1)

    def zmp(self) -> Array:
        """ZMP = centre of pressure p = Σ f_z r / Σ f_z over the contact points (N, 3).

        Rows of robots with no floor contact (Σ f_z = 0) are NaN-free zeros; see
        :meth:`in_contact`.
        """
        return self.measurements[:, MEAS_ZMP : MEAS_ZMP + 3]

    def in_contact(self) -> NDArray:
        return self.measurements[:, MEAS_FZ] > 0.0


class Simulator:
    """One robot: the API of :class:`BatchSimulator` with N = 1 and unbatched arrays.

    ``step`` raises :class:`SimulationDiverged` (after restoring the last good state)
    instead of returning a flag.
    """

    def __init__(
        self,
        model: Model | None = None,
        *,
        config: str | Path | dict | SimConfig | None = None,
        dt: float | None = None,
        integrator: str | None = None,
        simd: bool = True,
    ) -> None:
        self.batch = BatchSimulator(1, model, config=config, dt=dt, integrator=integrator, parallel=False, simd=simd)
        self.model = self.batch.model
        self.data = self.model.create_data()
        self.contacts = self.batch.contacts
        self.floor = self.batch.floor

    dt = property(lambda self: self.batch.dt)
    integrator = property(lambda self: self.batch.integrator)
    state = property(lambda self: self.batch.states[0], doc="The flat state (module doc), a view.")
    q = property(lambda self: self.batch.states[0, : self.model.nq])
    v = property(lambda self: self.batch.states[0, self.model.nq : self.model.nq + self.model.nv])
    time = property(lambda self: float(self.batch.time[0]))
    contact_force = property(lambda self: self.batch.contact_force[0], doc="(nc, 3) world forces")
    applied_torque = property(lambda self: self.batch.applied_torque[0], doc="motor torques of the last substep")

    def reset(self, q: Array | None = None, v: Array | None = None) -> None:
        self.batch.reset(q, v)

    def standing_configuration(self) -> Array:
        return self.batch.standing_configuration()

    def set_pd_gains(self, kp: Array | float, kd: Array | float) -> None:
        self.batch.set_pd_gains(kp, kd)

    def push(self, body: str | int, force: Array, torque: Array = (0.0, 0.0, 0.0), duration: float = 0.1) -> None:
        self.batch.push(body, force, torque, duration)

    def step(self, tau: Array | None = None, n_substeps: int = 1, q_target: Array | None = None) -> None:
        if tau is not None:
            tau = np.asarray(tau, dtype=float)
            if tau.shape != (self.model.njoints,):
                raise ValueError(f"tau must have shape ({self.model.njoints},), got {tau.shape}")
        if q_target is not None:
            q_target = np.asarray(q_target, dtype=float)
            if q_target.shape != (self.model.njoints,):
                raise ValueError(f"q_target must have shape ({self.model.njoints},), got {q_target.shape}")
        diverged = self.batch.step(tau, n_substeps, q_target)
        if diverged[0]:
            what = (
                "diverged (non-finite or exploding state)"
                if self.batch.status[0] == SIM_DIVERGED
                else "hit a singular articulated inertia"
            )
            raise SimulationDiverged(f"simulation {what} at t = {self.time:.4f} s; the state is the last good one")

    def foot_forces(self) -> Array:
        return self.batch.foot_forces()[0].copy()

    def zmp(self) -> Array | None:
        """Centre of pressure of the floor forces (paper Fig. 9's ZMP), or None off the floor."""
        return self.batch.zmp()[0].copy() if self.batch.in_contact()[0] else None

    def contact_positions(self) -> Array:
        return self.batch.contact_positions()[0]

    def com(self) -> Array:
        """Whole-body COG (a copy), measured at the last reported state."""
        return self.batch.com()[0].copy()

    def kinetic_energy(self) -> float:
        return kinetic_energy(self.model, self.data, self.q, self.v)

    def potential_energy(self) -> float:
        """Gravitational potential −Σ m_i gᵀ c_i (paper eq. 7)."""
        return potential_energy(self.model, self.data, self.q)

    def total_energy(self) -> float:
        """Kinetic + gravitational (the floor's elastic energy is not included)."""
        return self.kinetic_energy() + self.potential_energy()

    def momentum(self) -> tuple[Array, Array]:
        """Linear momentum and angular momentum about the world origin, world frame."""
        return momentum(self.model, self.data, self.q, self.v)


def _body_twists(model: Model, data, q: Array, v: Array) -> Array:
    from .rnea import forward_velocity_pass

    forward_velocity_pass(model.topology, model.body_kin, model.gravity, q, v, data.zero_v, data.body_work)
    return data.body_work[:, W_V : W_V + 6]


def kinetic_energy(model: Model, data, q: Array, v: Array) -> float:
    """T = Σ ½ V_iᵀ G_i V_i over the body twists (= ½ vᵀ M v)."""
    V = _body_twists(model, data, np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(v, dtype=float))
    return float(0.5 * np.einsum("bi,bij,bj->", V, model.spatial_inertia, V))


def momentum(model: Model, data, q: Array, v: Array) -> tuple[Array, Array]:
    """(P, L): Σ of each body's momentum G_i V_i moved to the world frame (L about the origin)."""
    q = np.ascontiguousarray(q, dtype=float)
    V = _body_twists(model, data, q, np.ascontiguousarray(v, dtype=float)).copy()
    forward_kinematics(model, data, q)
    P = np.zeros(3)
    L = np.zeros(3)
    for i in range(model.nbodies):
        h = model.spatial_inertia[i] @ V[i]
        R, p = data.oMi[i, :3, :3], data.oMi[i, :3, 3]
        Pw = R @ h[:3]
        P += Pw
        L += R @ h[3:] + np.cross(p, Pw)
    return P, L


__all__ = ["BatchSimulator", "SimConfig", "SimulationDiverged", "Simulator", "kinetic_energy", "momentum"]
