"""The scripted ZMP-gait controller: the reference of Kajita's preview control, played on the
simulated Rh-1 with joint PD, contact-consistent inverse-dynamics feed-forward and a COG–ZMP
balance stabiliser.

Per control period (the gait's dt, 5 ms; the PD itself runs inside every 1 ms substep):

1. **Feed-forward** — the torques that make the reference motion happen with the floor
   carrying the robot: M(q) a + h(q, v) = Sᵀ τ + Σ_f J_fᵀ F_f (the floating-base equation of
   ``dynamics``; J_f the world-aligned sole Jacobians of paper eq. 4). The base rows fix the
   total contact wrench; in double support it is shared between the feet in proportion to
   where the reference ZMP lies between them; the joint rows then give τ. Precomputed for
   the whole gait.
2. **Stabiliser** — body-position COG–ZMP feedback, the position-controlled form of Choi et
   al. (2007, "Posture/walking control for humanoid robot based on kinematic resolution of
   CoM Jacobian with embedded motion") and of Kajita et al. (2010, "Biped walking
   stabilization based on linear inverted pendulum tracking"): the pelvis target moves
   horizontally by Δ = k_c (c_ref − c) + k_z (p − p_ref), low-pass filtered, where p is the
   measured ZMP (centre of pressure of the contact forces) and c the measured COG. Moving the
   pelvis toward the side where the ZMP overshoots shifts the centre of pressure back within a
   few milliseconds (the stiff legs act on the feet), and the COG term removes drift. Each leg
   realises the move by Δθ = J_leg⁻¹ (−Δ, 0) — its sole moves by −Δ relative to the pelvis —
   with J_leg the leg's 6 × 6 block of the sole Jacobian at the reference posture.
3. **Joint PD** on the (corrected) reference angles taken ``lead`` (20 ms) ahead of the clock,
   which compensates the PD's tracking lag; torques clamped at the URDF efforts.

Gains (``ScriptedGains``) were tuned on the default 20-step gait and hold on turning, shorter,
longer, wider and faster gaits (``agents/walk.py`` prints the numbers).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

import dynamics as dyn
from dynamics.kinematics import frame_jacobian_world_aligned
from rh1_env.core import leg_mask
from rh1_env.gait.feedforward import contact_consistent_feedforward
from rh1_env.gait.reference import ReferenceGait

Array = NDArray[np.float64]
LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll")


def leg_joint_indices(model: dyn.Model) -> dict[str, NDArray]:
    """Joint indices of each leg, hip yaw to ankle roll: {"l": …, "r": …}."""
    return {s: np.array([model.joint_id(f"{s}_{j}") for j in LEG_JOINTS]) for s in "lr"}


def leg_correction(model: dyn.Model, data, q: Array, shift: Array, leg_idx: dict[str, NDArray]) -> dict[str, Array]:
    """Each leg's Δθ = J_leg⁻¹ (−Δ, 0) that moves the pelvis horizontally by Δ = ``shift`` over
    its sole, J_leg the leg's 6 × 6 block of the world-aligned sole Jacobian (paper eq. 4) at q;
    one forward-kinematics pass serves both soles."""
    dyn.forward_kinematics(model, data, q)
    twist = np.zeros(6)
    twist[:2] = -shift
    out = {}
    for side in "lr":
        fid = model.frame_id(f"{side}_sole")
        frame_jacobian_world_aligned(
            model.topology, model.frame_parent, data.oMf, data.oMi, data.joint_twists, fid, data.J
        )
        out[side] = np.linalg.solve(data.J[:, 6 + leg_idx[side]], twist)
    return out


@dataclass
class ScriptedGains:
    """Gains of the scripted controller (SI units)."""

    kp_leg: float = 2000.0  # N·m/rad
    kd_leg: float = 40.0  # N·m·s/rad
    kp_upper: float = 300.0  # arms and waist
    kd_upper: float = 6.0
    feedforward: bool = True
    stabilizer: bool = True
    k_com: float = 0.5  # pelvis shift per metre of COG error
    k_zmp: float = 0.3  # pelvis shift per metre of ZMP error
    leak: float = 20.0  # 1/s: bandwidth of the low-pass filter on the shift
    lead: float = 0.02  # s: joint targets taken this far ahead of the clock (compensates the PD lag)


class ScriptedZMPController:
    """Plays a :class:`ReferenceGait` on a :class:`dynamics.Simulator` (module doc)."""

    def __init__(self, sim: dyn.Simulator, ref: ReferenceGait, gains: ScriptedGains | None = None) -> None:
        self.sim = sim
        self.ref = ref
        self.gains = ScriptedGains() if gains is None else gains
        m = sim.model
        self.model = m
        leg = leg_mask(m)
        g = self.gains
        sim.set_pd_gains(np.where(leg, g.kp_leg, g.kp_upper), np.where(leg, g.kd_leg, g.kd_upper))
        self.tau_ff = contact_consistent_feedforward(m, ref) if g.feedforward else np.zeros((len(ref), m.njoints))
        self.substeps = max(1, round(ref.dt / sim.dt))
        self._leg_idx = leg_joint_indices(m)
        self._data = m.create_data()
        self.shift = np.zeros(2)  # the stabiliser's filtered pelvis shift (m)

    def reset_simulator(self) -> None:
        """Put the robot at the start of the reference (its first sample), resting on the floor."""
        self.sim.reset()
        self.sim.batch.reset_robot_on_floor(0, self.ref.q[0])

    def stabilize(self, k: int, q_target: Array) -> None:
        """COG–ZMP feedback through the legs (module doc): the pelvis target is moved horizontally
        by Δ = k_c (c_ref − c) + k_z (p − p_ref), low-pass filtered; each leg makes the move
        by Δθ = J_leg⁻¹ (−Δ, 0) (its sole moves by −Δ relative to the pelvis)."""
        g, sim, dt = self.gains, self.sim, self.ref.dt
        c = sim.com()[:2]
        z = sim.zmp()
        target = g.k_com * (self.ref.com[k, :2] - c)
        if z is not None:
            target += g.k_zmp * (z[:2] - self.ref.zmp[k])
        a = min(1.0, dt * g.leak)
        self.shift += a * (target - self.shift)
        if not np.any(self.shift):
            return
        for side, dq in leg_correction(self.model, self._data, self.ref.q[k], self.shift, self._leg_idx).items():
            q_target[self._leg_idx[side]] += dq  # at the reference configuration

    def step(self) -> None:
        """One control period: targets and feed-forward at the current time, then the substeps."""
        k = self.ref.index(self.sim.time)
        q_target = self.ref.q[self.ref.index(self.sim.time + self.gains.lead), 7:].copy()
        if self.gains.stabilizer:
            self.stabilize(k, q_target)
        self.sim.step(self.tau_ff[k], n_substeps=self.substeps, q_target=q_target)

    def run(self, duration: float | None = None, on_step=None, progress=None) -> dict:
        """Play the gait (or ``duration`` seconds); returns logged arrays. ``on_step(sim)`` is
        called after every control period (a recorder, say); ``progress(done, total)`` too."""
        T = self.ref.duration if duration is None else duration
        n = round(T / self.ref.dt)
        log = {k: [] for k in ("t", "q", "com", "zmp", "zmp_valid", "foot_fz")}
        diverged = False
        for i in range(n):
            try:
                self.step()
            except dyn.SimulationDiverged:
                diverged = True
                break
            sim = self.sim
            z = sim.zmp()
            log["t"].append(sim.time)
            log["q"].append(sim.q.copy())
            log["com"].append(sim.com())
            log["zmp"].append(np.zeros(3) if z is None else z)
            log["zmp_valid"].append(z is not None)
            log["foot_fz"].append(sim.foot_forces()[:, 2].copy())
            if on_step is not None:
                on_step(sim)
            if progress is not None:
                progress(i + 1, n)
        out = {k: np.array(v) for k, v in log.items()}
        out["diverged"] = diverged
        return out


@dataclass(frozen=True)
class WalkMetrics:
    """How well a played gait went (paper Fig. 9's criteria)."""

    distance: float  # m, pelvis travel in the horizontal plane
    reference_distance: float  # m
    final_yaw: float  # rad, pelvis heading at the end
    fell: bool  # the pelvis dropped below 0.4 m or the simulation diverged
    zmp_in_support: float  # fraction of single-support samples with the ZMP inside the support polygon
    zmp_rms: float  # m, ZMP tracking error (samples with floor contact)
    com_rms: float  # m, horizontal COG tracking error
    speed: float  # m/s, mean over the walking part

    def summary(self) -> str:
        return (
            f"distance {self.distance:.3f} m (reference {self.reference_distance:.3f} m), "
            f"speed {self.speed:.3f} m/s, final yaw {np.degrees(self.final_yaw):.1f}°, "
            f"{'FELL' if self.fell else 'no fall'}, ZMP in support polygon "
            f"{100 * self.zmp_in_support:.1f} % of single support, ZMP RMS {100 * self.zmp_rms:.2f} cm, "
            f"COG RMS {100 * self.com_rms:.2f} cm"
        )


def evaluate_walk(ref: ReferenceGait, log: dict) -> WalkMetrics:
    """Metrics of a :meth:`ScriptedZMPController.run` log against its reference."""
    from rh1_env.gait.footsteps import points_in_convex_polygon

    idx = np.array([ref.index(t) for t in log["t"]])
    valid = log["zmp_valid"]
    zmp = log["zmp"][:, :2]
    e_zmp = zmp - ref.zmp[idx]
    e_com = log["com"][:, :2] - ref.com[idx, :2]
    single = (ref.phase[idx] != 0) & valid
    inside = np.array(
        [
            len(ref.support_polygon(k)) >= 3 and bool(points_in_convex_polygon(z[None], ref.support_polygon(k))[0])
            for k, z in zip(idx, zmp, strict=True)
        ]
    )
    q = log["q"]
    travel = float(np.linalg.norm(q[-1, :2] - q[0, :2]))
    walking = ref.params.duration - ref.params.t_start - ref.params.t_end
    return WalkMetrics(
        distance=travel,
        reference_distance=float(np.linalg.norm(ref.q[-1, :2] - ref.q[0, :2])),
        final_yaw=float(2.0 * np.arctan2(q[-1, 5], q[-1, 6])),
        fell=bool(log.get("diverged", False) or q[:, 2].min() < 0.4),
        zmp_in_support=float(inside[single].mean()) if single.any() else 0.0,
        zmp_rms=float(np.sqrt((e_zmp[valid] ** 2).sum(axis=1).mean())),
        com_rms=float(np.sqrt((e_com**2).sum(axis=1).mean())),
        speed=travel / walking,
    )


class ScriptedPolicy:
    """The scripted controller as a policy on ``Rh1Walk-v0`` or ``Rh1Walk-v1`` observations (observation → action).

    With the env's default residual actions, PD and feed-forward on the reference already run
    inside the env (the zero action plays the reference); this policy adds the controller's
    COG–ZMP stabiliser from the observation alone: the measured COG and ZMP and the reference
    COG and ZMP now (stance-sole frame), the low-pass filtered pelvis shift Δ, and each leg's
    Δθ = J_leg⁻¹ (−Δ, 0) with J_leg at the measured joint angles (pelvis-aligned axes). The
    action is Δθ / residual_scale on the leg joints (clipped to ±1), zero elsewhere.

    Works on one observation (shape (104,)) or a batch (N, 104); :meth:`reset` clears the
    filter (all rows, or the rows given), as after an episode's reset.
    """

    @staticmethod
    def default_gains() -> ScriptedGains:
        """The controller's gains with the filter at half its bandwidth (leak 10/s): at the env's
        50 Hz the filter runs 4× slower than the controller's 5 ms, and half the bandwidth keeps
        the loop as damped (12 seeded episodes: no falls; 20/s: one fall)."""
        return ScriptedGains(leak=10.0)

    @staticmethod
    def default_gains_v1() -> ScriptedGains:
        """The gains on ``Rh1Walk-v1`` (k_com 0.4, k_zmp 0.5, leak 4/s): its online reference has no
        multibody second stage, so its COG and ZMP targets disagree by ≈ 2 cm RMS and a slower, more
        ZMP-weighted stabiliser holds better. Chosen on seeds 100–299 (200 episodes, ``docs/gait.md``):
        0 falls, against 17 in 80 with v0's gains; the held-out table uses seeds 1000–1199."""
        return ScriptedGains(k_com=0.4, k_zmp=0.5, leak=4.0)

    def __init__(self, env, gains: ScriptedGains | None = None) -> None:
        core = env.unwrapped.core if hasattr(env, "unwrapped") and hasattr(env.unwrapped, "core") else env.core
        cfg = core.config
        if cfg.action_mode != "residual":
            raise ValueError(f"ScriptedPolicy needs action_mode='residual', got {cfg.action_mode!r}")
        from rh1_env.command_core import CommandCore, observation_structure_v1
        from rh1_env.core import observation_structure

        v1 = isinstance(core, CommandCore)
        if gains is None:
            gains = self.default_gains_v1() if v1 else self.default_gains()
        self.gains = gains
        self.model = m = core.model
        self.scale = float(cfg.residual_scale)
        self.dt = float(core.control_dt)
        self.s = observation_structure_v1() if v1 else observation_structure()
        self._leg_idx = leg_joint_indices(m)
        self._data = m.create_data()
        self._q = m.neutral_configuration()
        self.shift = np.zeros((1, 2))

    def reset(self, rows: NDArray | None = None) -> None:
        if rows is None:
            self.shift[:] = 0.0
        else:
            self.shift[rows] = 0.0

    def __call__(self, obs: Array, shift_residual: Array | None = None) -> Array:
        """The action for ``obs``; ``shift_residual`` (m, shape (2,) or (N, 2)) is added to the
        stabiliser's pelvis-shift target before its low-pass filter (the task-space channel of a
        residual policy, ``agents.train_ppo``)."""
        o = np.asarray(obs, dtype=float)
        single = o.ndim == 1
        o = np.atleast_2d(o)
        if self.shift.shape[0] != o.shape[0]:
            self.shift = np.zeros((o.shape[0], 2))
        s, g = self.s, self.gains
        ref_c = o[:, s["ref_com"]] if "ref_com" in s else o[:, s["ref_com_ahead"]][:, 0:2]  # the reference now
        ref_z = o[:, s["ref_zmp_ahead"]][:, 0:2]
        on_floor = (o[:, s["foot_force"]].sum(axis=1) > 0.0)[:, None]
        target = g.k_com * (ref_c - o[:, s["com"]][:, :2]) + g.k_zmp * (o[:, s["zmp"]] - ref_z) * on_floor
        if shift_residual is not None:
            r = np.asarray(shift_residual, dtype=float)
            if r.shape[-1] != 2 or r.reshape(-1, 2).shape[0] not in (1, o.shape[0]):
                raise ValueError(f"shift_residual must have shape (2,) or ({o.shape[0]}, 2), got {r.shape}")
            target = target + r.reshape(-1, 2)
        self.shift += min(1.0, self.dt * g.leak) * (target - self.shift)
        act = np.zeros((o.shape[0], self.model.njoints))
        for n in range(o.shape[0]):
            if not np.any(self.shift[n]):
                continue
            self._q[7:] = o[n, s["joint_pos"]]
            for side, dq in leg_correction(self.model, self._data, self._q, self.shift[n], self._leg_idx).items():
                act[n, self._leg_idx[side]] = dq / self.scale
        np.clip(act, -1.0, 1.0, out=act)
        return act[0] if single else act
