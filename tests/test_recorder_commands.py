"""Per-frame values in recordings (``EpisodeRecorder.record(frame=...)``): commanded and measured
velocity, references without a ReferenceGait (an online gait), footholds planned on the way, read
back from the ``.rrd`` with rerun.chunk.RrdReader and checked against what was logged."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

pytest.importorskip("rerun")
from rerun.chunk import RrdReader

import dynamics as dyn
from rh1_env.recorder import EnvRecording, EpisodeRecorder

N = 30  # frames
FOOT = (0.22, 0.13)


def read(path) -> tuple[dict, dict]:
    """{entity: {component: values per row}} for the temporal chunks, and the same (last row) for the static ones,
    plus each temporal entity's times under "sim_time"."""
    temporal: dict = {}
    static: dict = {}
    for ch in RrdReader(path).stream():
        rb = ch.to_record_batch()
        cols = {n: rb.column(i).to_pylist() for i, n in enumerate(rb.schema.names) if ":" in n}
        if ch.is_static:
            static.setdefault(ch.entity_path, {}).update({k: v[-1] for k, v in cols.items()})
        elif "sim_time" in rb.schema.names:
            cols["sim_time"] = rb.column(rb.schema.names.index("sim_time")).cast("int64").to_numpy() * 1e-9
            d = temporal.setdefault(ch.entity_path, {})
            for k, v in cols.items():
                d[k] = list(d.get(k, [])) + list(v)
    return temporal, static


def schedule() -> dict[str, np.ndarray]:
    """Synthetic per-frame values: a command schedule (forward, turn, side-step, stop), a noisy measured
    velocity, references that move, and a footstep plan that grows at frames 0, 10 and 20."""
    rng = np.random.default_rng(5)
    k = np.arange(N)
    cmd = np.zeros((N, 3))
    cmd[k < 8] = (0.19, 0.0, 0.0)
    cmd[(k >= 8) & (k < 16)] = (0.1, 0.0, 0.3)
    cmd[(k >= 16) & (k < 24)] = (0.0, 0.05, 0.0)
    vel = cmd + rng.normal(0.0, 0.01, (N, 3))
    zmp = np.column_stack([0.01 * k, 0.05 * np.sin(0.5 * k)])
    com = np.column_stack([0.01 * k - 0.002, 0.03 * np.sin(0.5 * k), np.full(N, 0.62)])
    plan = np.array([[0.0, 0.09, 0.0, 0], [0.1, -0.09, 0.0, 1], [0.2, 0.09, 0.1, 0], [0.3, -0.09, 0.3, 1]])
    steps = [plan[: 2 + min(k // 10, 2)] for k in range(N)]
    return {"command": cmd, "velocity": vel, "zmp_ref": zmp, "com_ref": com, "footsteps": steps}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A standing simulator recorded for N frames with every frame value, reference=None."""
    vals = schedule()
    sim = dyn.Simulator()
    path = tmp_path_factory.mktemp("cmd") / "cmd.rrd"
    rec = EpisodeRecorder(path, reference=None)
    rec.reserve(8)  # the buffers grow twice on the way: frame values must grow with them
    times = []
    for k in range(N):
        rec.record(sim, frame={key: v[k] for key, v in vals.items()})
        times.append(sim.time)
        sim.step(None, n_substeps=20)
    bp = rec.blueprint()
    assert rec.close() == path
    return vals, np.array(times), path, bp


def test_command_and_velocity_series_come_back_paired(recorded) -> None:
    vals, times, path, _ = recorded
    temporal, static = read(path)
    v = np.array(temporal["/plots/velocity"]["Scalars:scalars"], dtype=float)
    assert v.shape == (N, 6)
    np.testing.assert_allclose(temporal["/plots/velocity"]["sim_time"], times, atol=1e-9)
    np.testing.assert_allclose(v[:, 0::2], vals["command"], atol=1e-12)  # cmd vx, cmd vy, cmd ωz
    np.testing.assert_allclose(v[:, 1::2], vals["velocity"], atol=1e-12)  # measured, each beside its command
    names = static["/plots/velocity"]["SeriesLines:names"]
    assert names[0].startswith("cmd vx") and names[1].startswith("measured vx") and names[5].startswith("measured ωz")
    widths = static["/plots/velocity"]["SeriesLines:widths"]
    assert widths[0] > widths[1]  # the command is drawn as a wider, lighter band under the measurement


def test_per_frame_references_are_plotted_without_a_reference_gait(recorded) -> None:
    vals, _, path, _ = recorded
    temporal, static = read(path)
    z = np.array(temporal["/plots/zmp"]["Scalars:scalars"], dtype=float)
    np.testing.assert_allclose(z[:, 2:4], vals["zmp_ref"], atol=1e-12)
    c = np.array(temporal["/plots/cog"]["Scalars:scalars"], dtype=float)
    np.testing.assert_allclose(c[:, 2:4], vals["com_ref"][:, :2], atol=1e-12)
    assert static["/plots/zmp"]["SeriesLines:names"][2:] == ["ZMP x reference", "ZMP y reference"]
    pts = np.array([p[0] for p in temporal["/world/zmp_ref"]["Points3D:positions"]])
    np.testing.assert_allclose(pts[:, :2], vals["zmp_ref"], atol=1e-6)  # float32 in the file
    path_strip = np.array(static["/world/reference/zmp_path"]["LineStrips3D:strips"][0])
    np.testing.assert_allclose(path_strip[:, :2], vals["zmp_ref"], atol=1e-6)


def test_footsteps_are_drawn_when_the_plan_changes(recorded) -> None:
    vals, times, path, _ = recorded
    temporal, _ = read(path)
    fp = temporal["/world/footprints"]
    np.testing.assert_allclose(fp["sim_time"], times[[0, 10, 20]], atol=1e-9)  # only where the plan changed
    plans = [vals["footsteps"][k] for k in (0, 10, 20)]
    for strips, plan in zip(fp["LineStrips3D:strips"], plans, strict=True):
        assert len(strips) == len(plan)
        for s, (x, y, yaw, _) in zip(strips, plan, strict=True):
            s = np.array(s)
            assert s.shape == (5, 3)
            np.testing.assert_allclose(s[0], s[-1])  # closed
            np.testing.assert_allclose(s[:4, :2].mean(axis=0), (x, y), atol=1e-6)
            np.testing.assert_allclose(np.linalg.norm(s[1, :2] - s[0, :2]), FOOT[0], atol=1e-6)
            np.testing.assert_allclose(np.linalg.norm(s[2, :2] - s[1, :2]), FOOT[1], atol=1e-6)
            d = s[0, :2] - s[1, :2]  # the foot's length runs along its yaw
            np.testing.assert_allclose(np.arctan2(d[1], d[0]), yaw, atol=1e-6)


def test_blueprint_frames_the_robot_and_shows_the_velocity_plot(recorded) -> None:
    import rerun.blueprint as rrb

    *_, bp = recorded

    def views(c):
        for x in getattr(c, "contents", ()):
            yield from views(x) if isinstance(x, rrb.Container) else [x]

    all_views = list(views(bp.root_container))
    assert "/plots/velocity" in [str(v.origin) for v in all_views]
    (scene,) = [v for v in all_views if isinstance(v, rrb.Spatial3DView)]
    eye = scene.properties["EyeControls3D"]
    assert eye.tracking_entity.as_arrow_array().to_pylist() == ["/world/robot/pelvis"]
    pos, target = (np.array(c.as_arrow_array().to_pylist()[0]) for c in (eye.position, eye.look_target))
    assert 1.5 < np.linalg.norm(pos - target) < 4.0  # close enough to see the legs of a 1.35 m robot
    plain = EpisodeRecorder("unused.rrd")
    assert "/plots/velocity" not in [str(v.origin) for v in views(plain.blueprint().root_container)]


def test_missing_values_are_gaps_and_bad_frames_are_named(tmp_path) -> None:
    sim = dyn.Simulator()
    rec = EpisodeRecorder(tmp_path / "gaps.rrd")
    for k in range(6):
        rec.record(sim, frame={"command": (0.19, 0.0, 0.0)} if k % 2 == 0 else None)
        sim.step(None, n_substeps=20)
    with pytest.raises(ValueError, match="command"):
        rec.record(sim, frame={"command": (0.19, 0.0)})
    with pytest.raises(ValueError, match="footsteps"):
        rec.record(sim, frame={"footsteps": np.zeros((3, 3))})
    with pytest.raises(ValueError, match="unknown frame key 'comand'"):
        rec.record(sim, frame={"comand": (0.19, 0.0, 0.0)})
    rec.close()
    temporal, _ = read(tmp_path / "gaps.rrd")
    v = np.array(temporal["/plots/velocity"]["Scalars:scalars"], dtype=float)
    assert v.shape == (6, 6)
    np.testing.assert_allclose(v[0::2, 0], 0.19)
    assert np.isnan(v[1::2, 0]).all() and np.isnan(v[:, 1]).all()  # no velocity logged at all
    assert "/world/zmp_ref" not in temporal and "/world/footprints" not in temporal


def test_env_recording_reads_frame_values_from_info_without_a_reference(tmp_path) -> None:
    sim = dyn.Simulator()
    env = SimpleNamespace(unwrapped=SimpleNamespace(core=SimpleNamespace(sim=sim), spec=None, reference=None))
    rec = EnvRecording(str(tmp_path / "ep_{episode}.rrd"))
    rec.start(env, {"command": np.array([0.19, 0.0, 0.0])})
    for k in range(4):
        sim.step(None, n_substeps=20)
        info = {
            "reward_alive": 1.0,
            "command": np.array([0.19, 0.0, 0.1 * k]),
            "velocity": np.array([0.18, 0.01, 0.1 * k - 0.01]),
            "zmp_ref": np.array([0.01 * k, 0.0]),
            "com_ref": np.array([0.01 * k, 0.0, 0.62]),
            "footsteps": np.array([[0.0, 0.09, 0.0, 0.0], [0.1, -0.09, 0.0, 1.0]]),
            "pushes": 0,
        }
        rec.step(env, 1.5, info)
    del env.unwrapped.reference  # a v1 env may have no ReferenceGait attribute at all
    rec.start(env)
    rec.step(env, 1.0, {})
    rec.flush()
    assert rec.written == [tmp_path / "ep_0.rrd", tmp_path / "ep_1.rrd"]
    temporal, _ = read(tmp_path / "ep_0.rrd")
    v = np.array(temporal["/plots/velocity"]["Scalars:scalars"], dtype=float)
    np.testing.assert_allclose(v[:, 4], [0.0, 0.0, 0.1, 0.2, 0.3])  # cmd ωz, reset frame first
    np.testing.assert_allclose(v[1:, 5], [-0.01, 0.09, 0.19, 0.29])
    assert np.isnan(v[0, 1])
    z = np.array(temporal["/plots/zmp"]["Scalars:scalars"], dtype=float)
    np.testing.assert_allclose(z[1:, 2], [0.0, 0.01, 0.02, 0.03])
    assert len(temporal["/world/footprints"]["sim_time"]) == 1
    r = np.array(temporal["/plots/reward"]["Scalars:scalars"], dtype=float)
    np.testing.assert_allclose(r[1:], [[1.0, 1.5]] * 4)
    assert "/plots/velocity" not in read(tmp_path / "ep_1.rrd")[0]


def test_scene_picture_draws_the_velocity_plot_and_the_planned_footholds(recorded, tmp_path) -> None:
    from agents.scene import at, load, render

    _, times, path, _ = recorded
    _, temporal = load(path)
    assert len(at(temporal, "/world/footprints", "LineStrips3D:strips", times[15])) == 3  # the plan of frame 10
    assert render(path, float(times[15]), tmp_path / "scene.png").stat().st_size > 20_000
