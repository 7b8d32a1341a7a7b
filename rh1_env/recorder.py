"""Rerun logging of Rh-1 episodes: the robot, COG, ZMP, support polygon, footprints, reaction forces.

:class:`EpisodeRecorder` takes frames from a :class:`dynamics.Simulator` or one robot of a
:class:`dynamics.BatchSimulator` (``record``), buffers them, and writes the whole episode to
Rerun as columns (``send_columns``, one chunk per entity) when it is closed, so logging
costs a copy per frame while the episode runs. :class:`RerunRecorderWrapper` records a
``Rh1Walk-v0`` episode per reset (reward terms included); the env's ``render_mode="rerun"``
uses it. ``rh1 demo`` and ``rh1 view`` (:mod:`agents.cli`) are the command-line front ends.

Entities (timeline ``sim_time``, a duration; static ones logged once):

=======================================  ======================================================
``world/floor``                          the floor plate (static)
``world/footprints``                     planned footprints (static, with a reference; else the frames'
                                         ``footsteps``, a row where the plan changed)
``world/reference/zmp_path``             the reference ZMP path (static; from a reference, else the frames'
                                         ``zmp_ref``)
``world/robot/{boxes,cylinders,spheres}`` the URDF's visual shapes, posed in the world every frame
                                         (sizes and colours static); ``world/robot/pelvis`` the base
``world/cog``, ``world/cog_trail``       the COG, and its last ``trail`` seconds (every 0.1 s)
``world/zmp``, ``world/zmp_ref``         measured ZMP (centre of pressure; frames with floor contact)
                                         and the reference ZMP (a reference's, else the frames' ``zmp_ref``)
``world/support_polygon``                convex hull of the loaded contact points (when it changes)
``world/forces/<foot frame>``            each foot's floor force at its centre of pressure (1 mm/N)
``world/forces/points``                  every contact point's force (``contact_points=True``)
``plots/zmp``                            ZMP x, y and their references (paper Fig. 9)
``plots/cog``                            COG x, y and their references
``plots/force``                          vertical reaction force per foot (paper Fig. 10)
``plots/reward``                         reward terms and their total (env episodes)
``plots/velocity``                       commanded and measured vx, vy (m/s), ωz (rad/s), in pairs:
                                         ``cmd vx`` (wide, lighter) then ``measured vx`` (thin), …
=======================================  ======================================================

Per-frame values (``record(sim, frame={...})``; ``EnvRecording`` takes them from the env's ``info``
under the same keys; each optional, NaN gaps where a frame lacks one):

=================  ==========  =========================================================================
``command``        (3,)        commanded (vx m/s, vy m/s, ωz rad/s), robot heading frame
``velocity``       (3,)        measured (vx, vy, ωz), same frame
``zmp_ref``        (2,)        reference ZMP (world x, y): ``plots/zmp`` and ``world/zmp_ref`` when
                               ``reference`` is None (a ``ReferenceGait``, when given, wins)
``com_ref``        (3,)        reference COG (world): ``plots/cog``, likewise
``footsteps``      (K, 4)      footholds planned so far, rows (x, y, yaw, side: 0 left, 1 right; world):
                               ``world/footprints`` (foot rectangles, ``foot_size`` or GaitParams'),
                               logged when the plan changes
=================  ==========  =========================================================================

The default blueprint puts the 3-D view (its camera 2.3 m from the robot, following
``world/robot/pelvis``) beside the plots, with ``plots/velocity`` under the 3-D view when
commands or velocities were recorded.

Sinks: ``sink="file"`` (default; ``path``), ``"spawn"`` (a local viewer) or ``"serve"``
(a gRPC server and the web viewer). Written against rerun-sdk 0.41.
"""

from __future__ import annotations

import uuid
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from numba import njit
from numpy.typing import NDArray

Array = NDArray[np.float64]
SINKS = ("file", "spawn", "serve")
COLORS = {
    "zmp": (230, 60, 50),
    "zmp_ref": (30, 30, 30),
    "cog": (40, 90, 230),
    "cog_ref": (120, 150, 250),
    "polygon": (60, 170, 90),
    "footprint": (150, 150, 150),
    "force": (240, 160, 20),
}
FRAME_KEYS = {"command": 3, "velocity": 3, "zmp_ref": 2, "com_ref": 3, "footsteps": 4}
"""Per-frame values ``EpisodeRecorder.record(frame=...)`` takes (and ``EnvRecording`` reads from ``info``): their
widths; ``footsteps`` is (K, 4), the others vectors."""
VELOCITY_COLORS = [(31, 119, 180), (44, 160, 44), (214, 39, 40)]  # vx, vy, ωz: measured; commanded lighter
EYE_OFFSET = np.array([1.65, -1.55, 0.4])  # the 3-D view's camera, from the point it looks at (m)
PALETTE = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
]


def _lighter(c: tuple, amount: float = 0.55) -> tuple:
    """The colour c mixed with white (amount 0: c, 1: white)."""
    return tuple(round(v + amount * (255 - v)) for v in c)


def _rerun():
    try:
        import rerun as rr
        import rerun.blueprint as rrb
    except ImportError as e:  # pragma: no cover - the viz extra is missing
        raise ImportError('Rerun logging needs rerun-sdk: pip install -e ".[viz]"') from e
    return rr, rrb


@njit(cache=True)
def hull_rings(points: Array, mask: NDArray, out: Array, lengths: NDArray) -> None:
    """Per frame k: the closed convex hull (counter-clockwise, Andrew's monotone chain) of the 2-D
    points[k, mask[k]] into out[k, :lengths[k]] (first point repeated at the end; fewer than
    three points: the points themselves)."""
    nf, npts = points.shape[0], points.shape[1]
    idx = np.empty(npts, np.int64)
    hull = np.empty(2 * npts + 1, np.int64)
    for k in range(nf):
        m = 0
        for i in range(npts):
            if mask[k, i]:
                # insertion sort by (x, y)
                j = m
                while j > 0 and (
                    points[k, idx[j - 1], 0] > points[k, i, 0]
                    or (points[k, idx[j - 1], 0] == points[k, i, 0] and points[k, idx[j - 1], 1] > points[k, i, 1])
                ):
                    idx[j] = idx[j - 1]
                    j -= 1
                idx[j] = i
                m += 1
        if m < 3:
            for j in range(m):
                out[k, j, 0] = points[k, idx[j], 0]
                out[k, j, 1] = points[k, idx[j], 1]
            lengths[k] = m
            continue
        h = 0
        for t in range(2):  # lower hull, then upper hull
            start = h
            for jj in range(m):
                j = jj if t == 0 else m - 1 - jj
                p = idx[j]
                while h >= start + 2:
                    a, b = hull[h - 2], hull[h - 1]
                    cr = (points[k, b, 0] - points[k, a, 0]) * (points[k, p, 1] - points[k, a, 1]) - (
                        points[k, b, 1] - points[k, a, 1]
                    ) * (points[k, p, 0] - points[k, a, 0])
                    if cr > 1e-12:
                        break
                    h -= 1
                hull[h] = p
                h += 1
            h -= 1  # the last point of each half starts the other
        for j in range(h):
            out[k, j, 0] = points[k, hull[j], 0]
            out[k, j, 1] = points[k, hull[j], 1]
        out[k, h, 0] = out[k, 0, 0]
        out[k, h, 1] = out[k, 0, 1]
        lengths[k] = h + 1


@njit(cache=True)
def quat_kernel(R: Array, out: Array) -> None:
    """out[k] = the unit quaternion (x, y, z, w) of the rotation R[k] (3 × 3), Shepperd's method
    (the largest of w, x, y, z from the trace, the others from the off-diagonal sums)."""
    for k in range(R.shape[0]):
        m = R[k]
        tr = m[0, 0] + m[1, 1] + m[2, 2]
        if tr > m[0, 0] and tr > m[1, 1] and tr > m[2, 2]:
            s = 2.0 * np.sqrt(1.0 + tr)
            x, y, z, w = (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s
        elif m[0, 0] >= m[1, 1] and m[0, 0] >= m[2, 2]:
            s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
            x, y, z, w = 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s
        elif m[1, 1] >= m[2, 2]:
            s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
            x, y, z, w = (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s
        else:
            s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
            x, y, z, w = (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s
        nrm = np.sqrt(x * x + y * y + z * z + w * w)
        out[k, 0], out[k, 1], out[k, 2], out[k, 3] = x / nrm, y / nrm, z / nrm, w / nrm


@njit(cache=True)
def shape_poses(world: Array, body: NDArray, placement: Array, centers: Array, quats: Array) -> None:
    """World pose of shapes fixed on bodies, per frame: T = T_body · placement (paper eq. 8's g_st);
    world[k, b] = (R row-major, p); out rows k·K + s (K shapes): centre and quaternion (x, y, z, w)."""
    n, K = world.shape[0], body.shape[0]
    R = np.empty((1, 3, 3))
    for k in range(n):
        for s in range(K):
            w = world[k, body[s]]
            P = placement[s]
            for i in range(3):
                for j in range(3):
                    R[0, i, j] = w[3 * i] * P[0, j] + w[3 * i + 1] * P[1, j] + w[3 * i + 2] * P[2, j]
                centers[k * K + s, i] = w[3 * i] * P[0, 3] + w[3 * i + 1] * P[1, 3] + w[3 * i + 2] * P[2, 3] + w[9 + i]
            quat_kernel(R, quats[k * K + s : k * K + s + 1])


@njit(cache=True)
def sphere_bottoms(world: Array, body: NDArray, local: Array, radius: Array, out: Array) -> None:
    """World position of the lowest point of contact spheres per frame: R_b c + p_b − ρ e_z."""
    for k in range(world.shape[0]):
        for s in range(body.shape[0]):
            w = world[k, body[s]]
            for i in range(3):
                out[k, s, i] = (
                    w[3 * i] * local[s, 0] + w[3 * i + 1] * local[s, 1] + w[3 * i + 2] * local[s, 2] + w[9 + i]
                )
            out[k, s, 2] -= radius[s]


def _quat_xyzw(R: Array) -> Array:
    """Unit quaternions (x, y, z, w) of rotation matrices (..., 3, 3): (M, 4)."""
    R = np.ascontiguousarray(R, dtype=np.float64).reshape(-1, 3, 3)
    out = np.empty((R.shape[0], 4))
    quat_kernel(R, out)
    return out


class EpisodeRecorder:
    """Buffers the frames of one episode and writes them to Rerun on :meth:`close` (module doc).

    ``model``/``contacts`` default to those of the first simulator recorded. ``trail`` is the
    COG trail in seconds; ``force_scale`` the arrow length per newton (m/N).
    """

    def __init__(
        self,
        path: str | Path | None = "runs/episode.rrd",
        *,
        sink: str = "file",
        application_id: str = "rh1_walk",
        recording_name: str | None = None,
        reference=None,
        contact_points: bool = False,
        trail: float = 2.0,
        force_scale: float = 1e-3,
        foot_size: tuple[float, float] | None = None,
    ) -> None:
        if sink not in SINKS:
            raise ValueError(f"sink must be one of {SINKS}, got {sink!r}")
        if sink == "file" and path is None:
            raise ValueError("sink='file' needs a path")
        if not (trail >= 0.0 and force_scale > 0.0):
            raise ValueError("trail must be ≥ 0 and force_scale > 0")
        self.path = None if path is None else Path(path)
        self.sink = sink
        self.application_id = application_id
        self.recording_name = recording_name
        self.reference = reference
        self.contact_points = contact_points
        self.trail = float(trail)
        self.force_scale = float(force_scale)
        self.foot_size = None if foot_size is None else (float(foot_size[0]), float(foot_size[1]))
        self._n = 0
        self._capacity = 1024
        self._t = np.zeros(0)
        self._rewards: dict[str, list] = {}
        self._frames: dict[str, Array] = {}  # per-frame values (FRAME_KEYS but footsteps), NaN where absent
        self._footsteps: list[tuple[int, Array]] = []  # (frame, (K, 4) footholds) where the plan changed
        self._batch = None
        self.url: str | None = None

    def __len__(self) -> int:
        return self._n

    # -- buffering ----------------------------------------------------------------------
    def record(
        self, sim, robot: int = 0, rewards: dict[str, float] | None = None, frame: dict[str, Any] | None = None
    ) -> None:
        """Buffer the current frame of ``sim`` (a Simulator, or robot ``robot`` of a BatchSimulator).

        ``rewards``: reward terms of this frame (``plots/reward``). ``frame``: any of the per-frame
        values of :data:`FRAME_KEYS` (``command``, ``velocity``, ``zmp_ref``, ``com_ref``,
        ``footsteps``; module doc); a wrong shape or an unknown key raises ``ValueError``.
        """
        values = self._check_frame(frame) if frame else {}
        batch = getattr(sim, "batch", sim)
        if batch is not self._batch:
            self._start(batch)
        k = self._n
        if k == self._t.shape[0]:
            self._grow()
        r = robot
        self._t[k] = batch.time[r]
        self._q[k] = batch.states[r, : self._nq]
        self._meas[k] = batch.measurements[r]
        self._world[k] = batch._world[r]  # every body's world pose (R, p), from the step's report
        self._cf[k] = batch.contact_force[r]
        self._n = k + 1
        if rewards is not None:
            for key, v in rewards.items():
                col = self._rewards.setdefault(key, [np.nan] * k)
                col += [np.nan] * (k - len(col))
                col.append(float(v))
        for key, v in values.items():
            if key == "footsteps":
                if not self._footsteps or not np.array_equal(self._footsteps[-1][1], v):
                    self._footsteps.append((k, v))
                continue
            if key not in self._frames:
                self._frames[key] = np.full((self._t.shape[0], FRAME_KEYS[key]), np.nan)
            self._frames[key][k] = v

    @staticmethod
    def _check_frame(frame: dict[str, Any]) -> dict[str, Array]:
        out = {}
        for key, v in frame.items():
            if key not in FRAME_KEYS:
                raise ValueError(f"record: unknown frame key {key!r} (known: {', '.join(FRAME_KEYS)})")
            if v is None:
                continue
            a = np.array(v, dtype=np.float64)
            d = FRAME_KEYS[key]
            if key == "footsteps":
                a = a.reshape(0, 4) if a.size == 0 else a
                if a.ndim != 2 or a.shape[1] != 4:
                    raise ValueError(f"record: frame['footsteps'] must have shape (K, 4), got {a.shape}")
            elif a.shape != (d,):
                raise ValueError(f"record: frame[{key!r}] must have shape ({d},), got {a.shape}")
            out[key] = a
        return out

    def reserve(self, frames: int) -> None:
        """Room for ``frames`` frames up front (the buffers otherwise double as they fill)."""
        self._capacity = max(int(frames), 1)

    def _start(self, batch) -> None:
        if self._batch is not None:
            if batch.model is not self._batch.model:
                raise ValueError("record: every frame of an episode must come from one model")
            self._batch = batch
            return
        self._batch = batch
        m, cap = batch.model, self._capacity
        self._nq = m.nq
        self._t, self._q = np.zeros(cap), np.zeros((cap, m.nq))
        self._meas = np.zeros((cap, batch.measurements.shape[1]))
        self._world, self._cf = np.zeros((cap, m.nbodies, 12)), np.zeros((cap, batch.contacts.count, 3))

    def _grow(self) -> None:
        for name in ("_t", "_q", "_meas", "_world", "_cf"):
            a = getattr(self, name)
            setattr(self, name, np.concatenate([a, np.zeros_like(a)]))
        for key, a in self._frames.items():
            self._frames[key] = np.concatenate([a, np.full_like(a, np.nan)])

    # -- writing --------------------------------------------------------------------------
    def _stream(self):
        rr, _ = _rerun()
        rec = rr.RecordingStream(self.application_id, recording_id=str(uuid.uuid4()))
        bp = self.blueprint()
        if self.sink == "file":
            self.path.parent.mkdir(parents=True, exist_ok=True)
            rec.save(self.path, default_blueprint=bp)
        elif self.sink == "spawn":
            rec.spawn(default_blueprint=bp)
        else:
            self.url = rec.serve_grpc(default_blueprint=bp)
            rr.serve_web_viewer(connect_to=self.url, open_browser=False)
        if self.recording_name:
            rec.send_recording_name(self.recording_name)
        return rr, rec

    def blueprint(self):
        """The default layout: the 3-D scene, framed on the robot and following its pelvis, beside the
        ZMP, COG, force and reward plots; with commands recorded, their plot under the scene."""
        _, rrb = _rerun()
        legend = rrb.PlotLegend(corner=rrb.Corner2D.LeftTop)
        plots = [
            rrb.TimeSeriesView(name="ZMP (m)", origin="/plots/zmp", plot_legend=legend),
            rrb.TimeSeriesView(name="COG (m)", origin="/plots/cog", plot_legend=legend),
            rrb.TimeSeriesView(name="vertical reaction force (N)", origin="/plots/force", plot_legend=legend),
        ]
        if self._rewards:
            plots.append(rrb.TimeSeriesView(name="reward terms", origin="/plots/reward", plot_legend=legend))
        scene = rrb.Spatial3DView(name="Rh-1", origin="/world", eye_controls=self.eye())
        if "command" in self._frames or "velocity" in self._frames:
            velocity = rrb.TimeSeriesView(
                name="commanded vs measured velocity (m/s, rad/s)", origin="/plots/velocity", plot_legend=legend
            )
            scene = rrb.Vertical(scene, velocity, row_shares=[3, 2])
        return rrb.Blueprint(rrb.Horizontal(scene, rrb.Vertical(*plots), column_shares=[3, 2]), collapse_panels=True)

    def eye(self):
        """The 3-D view's camera: 2.3 m from the robot's first pelvis position, in front of it and to its
        right, looking at its hips, and following ``world/robot/pelvis``."""
        _, rrb = _rerun()
        p = self._world[0, 0, 9:12].copy() if self._n else np.array([0.0, 0.0, 0.7])
        target = p + np.array([0.0, 0.0, -0.15])
        return rrb.EyeControls3D(
            position=target + EYE_OFFSET,
            look_target=target,
            eye_up=[0.0, 0.0, 1.0],
            tracking_entity="/world/robot/pelvis",
        )

    def _foot_strips(self, steps: Array, h: float) -> list[Array]:
        """Closed foot rectangles (5 points each, just above the floor) at footholds (x, y, yaw)."""
        from rh1_env.gait.footsteps import foot_corners

        if self.foot_size is not None:
            length, width = self.foot_size
        else:
            from rh1_env.gait import GaitParams

            p = self.reference.params if self.reference is not None else GaitParams()
            length, width = p.foot_length, p.foot_width
        return [
            np.column_stack([foot_corners(x, y, yaw, length, width)[[0, 1, 2, 3, 0]], np.full(5, h + 1e-3)])
            for x, y, yaw in steps
        ]

    def close(self) -> Path | str | None:
        """Write the episode (static scene, then every entity as columns); returns the file or URL."""
        if not self._n:
            raise RuntimeError("close: no frames recorded")
        rr, rec = self._stream()
        batch = self._batch
        m = batch.model
        n = self._n
        f = {"t": self._t[:n], "q": self._q[:n], "meas": self._meas[:n], "world": self._world[:n], "cf": self._cf[:n]}
        nf = len(batch.contacts.frames)
        meas = f["meas"]
        f["com"], f["zmp"], f["contact"] = meas[:, 0:3], meas[:, 3:6], meas[:, 6] > 0.0
        f["foot_force"] = meas[:, 7 : 7 + 3 * nf].reshape(n, nf, 3)
        times = rr.TimeColumn("sim_time", duration=f["t"])
        h = batch.floor.height

        def series(path: str, columns: list[tuple[str, Array, tuple]], widths: list[float] | None = None) -> None:
            """Several scalar series in one entity (a row per frame; NaN where a series has no value)."""
            rec.log(
                path,
                rr.SeriesLines(
                    colors=[c for _, _, c in columns],
                    names=[nm for nm, _, _ in columns],
                    widths=widths or [1.5] * len(columns),
                ),
                static=True,
            )
            vals = np.column_stack([v for _, v, _ in columns]).ravel()
            rec.send_columns(
                path, indexes=[times], columns=rr.Scalars.columns(scalars=vals).partition([len(columns)] * n)
            )

        # static scene
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        x0, x1 = f["q"][:, 0].min() - 1.0, f["q"][:, 0].max() + 1.0
        y0, y1 = f["q"][:, 1].min() - 1.0, f["q"][:, 1].max() + 1.0
        rec.log(
            "world/floor",
            rr.Boxes3D(
                mins=[[x0, y0, h - 0.01]], sizes=[[x1 - x0, y1 - y0, 0.01]], colors=[(200, 200, 195)], fill_mode="solid"
            ),
            static=True,
        )
        ref = self.reference
        frames = {k: v[:n] for k, v in self._frames.items()}
        if ref is not None:
            steps = np.array([(fs.x, fs.y, fs.yaw) for fs in ref.plan.footsteps]).reshape(-1, 3)
            rec.log(
                "world/footprints",
                rr.LineStrips3D(self._foot_strips(steps, h), colors=[COLORS["footprint"]], radii=[0.003]),
                static=True,
            )
            rec.log(
                "world/reference/zmp_path",
                rr.LineStrips3D(
                    [np.column_stack([ref.zmp, np.full(len(ref.zmp), h + 2e-3)])],
                    colors=[COLORS["zmp_ref"]],
                    radii=[0.002],
                ),
                static=True,
            )
        elif self._footsteps:  # the footholds planned so far, a row each time the plan changed
            rec.log(
                "world/footprints",
                rr.LineStrips3D.from_fields(colors=[COLORS["footprint"]], radii=[0.003]),
                static=True,
            )
            rec.send_columns(
                "world/footprints",
                indexes=[rr.TimeColumn("sim_time", duration=f["t"][[k for k, _ in self._footsteps]])],
                columns=rr.LineStrips3D.columns(
                    strips=[s for _, v in self._footsteps for s in self._foot_strips(v[:, :3], h)]
                ).partition([len(v) for _, v in self._footsteps]),
            )
        if ref is None and "zmp_ref" in frames:  # the reference ZMP path the frames carried, NaN gaps split it
            zr = frames["zmp_ref"]
            ok = np.isfinite(zr).all(axis=1)
            runs = np.split(np.flatnonzero(ok), np.flatnonzero(np.diff(np.flatnonzero(ok)) > 1) + 1)
            rec.log(
                "world/reference/zmp_path",
                rr.LineStrips3D(
                    [np.column_stack([zr[r], np.full(len(r), h + 2e-3)]) for r in runs if len(r) > 1],
                    colors=[COLORS["zmp_ref"]],
                    radii=[0.002],
                ),
                static=True,
            )
        # the robot: its URDF visual shapes posed in the world each frame, one entity per kind
        wd = np.ascontiguousarray(f["world"])
        pw = wd[:, :, 9:12]
        kinds = {"box": [], "cylinder": [], "sphere": []}
        for g in m.geometries:
            if g.role == "visual" and g.kind in kinds:
                kinds[g.kind].append(g)
        for kind, geoms in kinds.items():
            if not geoms:
                continue
            body = np.array([g.body for g in geoms], dtype=np.int64)
            centers, quats = np.empty((n * len(geoms), 3)), np.empty((n * len(geoms), 4))
            shape_poses(wd, body, np.stack([g.placement for g in geoms]), centers, quats)
            colors = [tuple(int(255 * c) for c in g.rgba[:3]) if g.rgba else (210, 210, 215) for g in geoms]
            parts = [len(geoms)] * n
            path = f"world/robot/{kind}es" if kind == "box" else f"world/robot/{kind}s"
            if kind == "box":
                cols = rr.Boxes3D.columns(centers=centers, quaternions=quats)
                rec.log(
                    path,
                    rr.Boxes3D.from_fields(
                        half_sizes=[np.array(g.size) / 2 for g in geoms], colors=colors, fill_mode="solid"
                    ),
                    static=True,
                )
            elif kind == "cylinder":
                cols = rr.Cylinders3D.columns(centers=centers, quaternions=quats)
                rec.log(
                    path,
                    rr.Cylinders3D.from_fields(
                        radii=[g.size[0] for g in geoms],
                        lengths=[g.size[1] for g in geoms],
                        colors=colors,
                        fill_mode="solid",
                    ),
                    static=True,
                )
            else:
                cols = rr.Ellipsoids3D.columns(centers=centers, quaternions=quats)
                rec.log(
                    path,
                    rr.Ellipsoids3D.from_fields(
                        half_sizes=[[g.size[0]] * 3 for g in geoms], colors=colors, fill_mode="solid"
                    ),
                    static=True,
                )
            rec.send_columns(path, indexes=[times], columns=cols.partition(parts))
        rec.send_columns(
            "world/robot/pelvis", indexes=[times], columns=rr.Points3D.columns(positions=pw[:, 0])
        )  # the base origin, for picking
        rec.log("world/robot/pelvis", rr.Points3D.from_fields(radii=[0.01], colors=[(0, 0, 0)]), static=True)
        cps = batch.contacts
        loaded = f["cf"][:, :, 2] > 0.0
        # the points whose positions are drawn: every one for the per-point arrows, else those that ever carry load
        used = np.arange(cps.count) if self.contact_points else np.flatnonzero(loaded.any(axis=0))
        cpu = np.empty((n, len(used), 3))
        sphere_bottoms(
            wd,
            cps.body[used].astype(np.int64),
            np.ascontiguousarray(cps.local[used]),
            np.ascontiguousarray(cps.radius[used]),
            cpu,
        )
        cp = np.zeros((n, cps.count, 3))
        cp[:, used] = cpu
        f["cp"] = cp

        # COG, ZMP, support polygon, forces
        com, zmp, contact = f["com"], f["zmp"], f["contact"]
        rec.send_columns("world/cog", indexes=[times], columns=rr.Points3D.columns(positions=com))
        rec.log("world/cog", rr.Points3D.from_fields(colors=[COLORS["cog"]], radii=[0.02]), static=True)
        # the trail: the last `trail` seconds, a point every ≥ 20 ms, updated every ≥ 0.1 s
        dt = float(np.median(np.diff(f["t"]))) if n > 1 else 1.0
        dt = dt if dt > 0.0 else 1.0  # frames at one instant (a reset frame recorded twice)
        every = max(1, round(0.02 / dt))
        span = max(1, round(self.trail / dt))
        rows = np.arange(0, n, max(every, round(0.1 / dt)))
        trail = [com[max(0, k - span) : k + 1 : every] for k in rows]
        rec.send_columns(
            "world/cog_trail",
            indexes=[rr.TimeColumn("sim_time", duration=f["t"][rows])],
            columns=rr.LineStrips3D.columns(strips=trail),
        )
        rec.log("world/cog_trail", rr.LineStrips3D.from_fields(colors=[COLORS["cog"]], radii=[0.004]), static=True)
        zt = rr.TimeColumn("sim_time", duration=f["t"][contact])
        rec.send_columns("world/zmp", indexes=[zt], columns=rr.Points3D.columns(positions=zmp[contact]))
        rec.log("world/zmp", rr.Points3D.from_fields(colors=[COLORS["zmp"]], radii=[0.015]), static=True)
        rings = np.zeros((n, 2 * len(used) + 2, 2))
        lengths = np.zeros(n, np.int64)
        hull_rings(np.ascontiguousarray(cpu[:, :, :2]), np.ascontiguousarray(loaded[:, used]), rings, lengths)
        rings = rings[:, : max(1, lengths.max())]
        rings3 = np.concatenate([rings, np.full((*rings.shape[:2], 1), h + 3e-3)], axis=2)
        # a row where the polygon changed (by 1 mm or its vertices), as the viewer shows the latest
        live = np.arange(rings.shape[1])[None, :] < lengths[:, None]
        moved = (np.abs(np.diff(rings, axis=0)).max(axis=2) * live[1:]).max(axis=1) > 1e-3
        keep = np.concatenate([[0], 1 + np.flatnonzero(moved | (np.diff(lengths) != 0))])
        polys = [rings3[k, : lengths[k]] for k in keep]
        rec.send_columns(
            "world/support_polygon",
            indexes=[rr.TimeColumn("sim_time", duration=f["t"][keep])],
            columns=rr.LineStrips3D.columns(strips=polys),
        )
        rec.log(
            "world/support_polygon", rr.LineStrips3D.from_fields(colors=[COLORS["polygon"]], radii=[0.004]), static=True
        )
        feet = batch.contacts.frames
        foot_of = batch.contacts.foot
        for j, name in enumerate(feet):
            sel = foot_of == j
            fz = np.where(loaded[:, sel], f["cf"][:, sel, 2], 0.0)
            tot = fz.sum(axis=1)
            cop = (fz[:, :, None] * f["cp"][:, sel]).sum(axis=1) / np.where(tot > 0, tot, 1.0)[:, None]
            ok = tot > 0
            ft = rr.TimeColumn("sim_time", duration=f["t"][ok])
            rec.send_columns(
                f"world/forces/{name}",
                indexes=[ft],
                columns=rr.Arrows3D.columns(origins=cop[ok], vectors=self.force_scale * f["foot_force"][ok, j]),
            )
            rec.log(
                f"world/forces/{name}", rr.Arrows3D.from_fields(colors=[COLORS["force"]], radii=[0.008]), static=True
            )
        series(
            "plots/force",
            [(f"{name} f_z", f["foot_force"][:, j, 2], PALETTE[j % len(PALETTE)]) for j, name in enumerate(feet)],
        )
        if self.contact_points:
            nc = f["cp"].shape[1]
            rec.send_columns(
                "world/forces/points",
                indexes=[times],
                columns=rr.Arrows3D.columns(
                    origins=f["cp"].reshape(-1, 3), vectors=self.force_scale * f["cf"].reshape(-1, 3)
                ).partition([nc] * n),
            )

        # time series against the reference (paper Fig. 9)
        zx = np.where(contact, zmp[:, 0], np.nan)
        zy = np.where(contact, zmp[:, 1], np.nan)
        zmp_cols = [("ZMP x", zx, COLORS["zmp"]), ("ZMP y", zy, (250, 140, 120))]
        cog_cols = [("COG x", com[:, 0], COLORS["cog"]), ("COG y", com[:, 1], COLORS["cog_ref"])]
        if ref is not None:
            idx = np.clip(np.round(f["t"] / ref.dt).astype(np.int64), 0, len(ref.t) - 1)  # ReferenceGait.index
            zr = np.column_stack([ref.zmp[idx], np.full(n, h)])
            rec.send_columns("world/zmp_ref", indexes=[times], columns=rr.Points3D.columns(positions=zr))
            rec.log("world/zmp_ref", rr.Points3D.from_fields(colors=[COLORS["zmp_ref"]], radii=[0.012]), static=True)
            zmp_cols += [
                ("ZMP x reference", ref.zmp[idx, 0], COLORS["zmp_ref"]),
                ("ZMP y reference", ref.zmp[idx, 1], (110, 110, 110)),
            ]
            cog_cols += [
                ("COG x reference", ref.com[idx, 0], (20, 40, 120)),
                ("COG y reference", ref.com[idx, 1], (70, 90, 160)),
            ]
        else:  # per-frame references (an online gait): NaN where a frame had none
            if "zmp_ref" in frames:
                zr = frames["zmp_ref"]
                ok = np.isfinite(zr).all(axis=1)
                rec.send_columns(
                    "world/zmp_ref",
                    indexes=[rr.TimeColumn("sim_time", duration=f["t"][ok])],
                    columns=rr.Points3D.columns(positions=np.column_stack([zr[ok], np.full(int(ok.sum()), h)])),
                )
                rec.log(
                    "world/zmp_ref", rr.Points3D.from_fields(colors=[COLORS["zmp_ref"]], radii=[0.012]), static=True
                )
                zmp_cols += [
                    ("ZMP x reference", zr[:, 0], COLORS["zmp_ref"]),
                    ("ZMP y reference", zr[:, 1], (110, 110, 110)),
                ]
            if "com_ref" in frames:
                cr = frames["com_ref"]
                cog_cols += [("COG x reference", cr[:, 0], (20, 40, 120)), ("COG y reference", cr[:, 1], (70, 90, 160))]
        series("plots/zmp", zmp_cols)
        series("plots/cog", cog_cols)
        if "command" in frames or "velocity" in frames:
            nan = np.full((n, 3), np.nan)
            cmd, vel = frames.get("command", nan), frames.get("velocity", nan)
            cols = []
            for j, (lab, unit) in enumerate((("vx", "m/s"), ("vy", "m/s"), ("ωz", "rad/s"))):
                c = VELOCITY_COLORS[j]
                cols += [(f"cmd {lab} ({unit})", cmd[:, j], _lighter(c)), (f"measured {lab} ({unit})", vel[:, j], c)]
            series("plots/velocity", cols, widths=[4.0, 1.5] * 3)
        if self._rewards:
            series(
                "plots/reward",
                [
                    (k, np.array(col + [np.nan] * (n - len(col))), PALETTE[j % len(PALETTE)])
                    for j, (k, col) in enumerate(self._rewards.items())
                ],
            )
        rec.flush()
        if self.sink == "file":
            rec.disconnect()
        self._n, self._rewards, self._frames, self._footsteps = 0, {}, {}, []
        return self.path if self.sink == "file" else self.url


def record_controller(controller, recorder: EpisodeRecorder, duration: float | None = None, progress=None) -> dict:
    """Run a :class:`agents.scripted.ScriptedZMPController` and record every control period."""
    recorder.reference = controller.ref if recorder.reference is None else recorder.reference
    recorder.reserve(round((controller.ref.duration if duration is None else duration) / controller.ref.dt) + 2)
    return controller.run(duration, on_step=lambda sim: recorder.record(sim), progress=progress)


class EnvRecording:
    """One ``.rrd`` per episode of a ``Rh1Walk-v0`` env: what the wrapper and ``render_mode="rerun"`` share."""

    def __init__(
        self,
        path: str | Path | None = "runs/rerun/episode_{episode:03d}.rrd",
        sink: str = "file",
        **recorder_kwargs: Any,
    ) -> None:
        if sink not in SINKS:
            raise ValueError(f"sink must be one of {SINKS}, got {sink!r}")
        if sink == "file" and path is None:
            raise ValueError("sink='file' needs a path")
        self.path = None if path is None else str(path)
        self.sink = sink
        self.kwargs = recorder_kwargs
        self.episode = -1
        self.recorder: EpisodeRecorder | None = None
        self.written: list = []

    def flush(self) -> None:
        """Write the episode in progress (if it has frames)."""
        if self.recorder is not None and len(self.recorder):
            self.written.append(self.recorder.close())
        self.recorder = None

    def start(self, env, info: dict | None = None) -> None:
        """After a reset: a new episode, its first frame (with the reset's ``info`` frame values, if given).

        The env's ``reference`` (a ``ReferenceGait``) may be None or absent (an online gait: the
        references then come per frame from ``info``)."""
        self.flush()
        self.episode += 1
        u = env.unwrapped
        path = self.path.format(episode=self.episode) if self.sink == "file" else None
        self.recorder = EpisodeRecorder(
            path,
            sink=self.sink,
            reference=getattr(u, "reference", None),
            recording_name=f"episode {self.episode}",
            **self.kwargs,
        )
        self.recorder.reserve(u.spec.max_episode_steps + 1 if u.spec and u.spec.max_episode_steps else 2048)
        self.recorder.record(u.core.sim, 0, frame=self.frame(info))

    def step(self, env, reward: float, info: dict) -> None:
        """After a step: its frame, reward terms (``info["reward_<term>"]``, and the total) and frame values."""
        rewards = {k[len("reward_") :]: v for k, v in info.items() if k.startswith("reward_")}
        rewards["total"] = reward
        self.recorder.record(env.unwrapped.core.sim, 0, rewards, frame=self.frame(info))

    @staticmethod
    def frame(info: dict | None) -> dict[str, Any] | None:
        """The :data:`FRAME_KEYS` values an env's ``info`` carries (None if none)."""
        if not info:
            return None
        out = {k: info[k] for k in FRAME_KEYS if info.get(k) is not None}
        return out or None


class RerunRecorderWrapper(gym.Wrapper):
    """Records each ``Rh1Walk-v0`` episode to Rerun (one ``.rrd`` per episode), reward terms included.

    ``path`` may contain ``{episode}`` (default ``runs/rerun/episode_{episode:03d}.rrd``); with
    ``sink="spawn"`` or ``"serve"`` each episode goes to the viewer instead. The episode in
    progress is written at the next reset and at ``close``; ``written`` lists what was written.
    """

    def __init__(
        self,
        env,
        path: str | Path | None = "runs/rerun/episode_{episode:03d}.rrd",
        *,
        sink: str = "file",
        **recorder_kwargs: Any,
    ) -> None:
        super().__init__(env)
        if not hasattr(env.unwrapped, "core"):
            raise TypeError("RerunRecorderWrapper records Rh1Walk-v0 environments")
        self.recording = EnvRecording(path, sink, **recorder_kwargs)
        if hasattr(env.unwrapped.core, "footsteps_in_info"):  # Rh1Walk-v1: footholds for the footprints
            env.unwrapped.core.footsteps_in_info = True

    @property
    def written(self) -> list:
        return self.recording.written

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.recording.start(self.env, info)
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.recording.step(self.env, reward, info)
        return obs, reward, terminated, truncated, info

    def close(self) -> None:
        self.recording.flush()
        super().close()
