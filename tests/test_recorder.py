"""Rerun recordings read back with rerun.chunk.RrdReader: entity paths, row counts, and the
logged robot pose against forward kinematics (POE, an independent code path)."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("rerun")
from rerun.chunk import RrdReader

import dynamics as dyn
import rh1_env  # noqa: F401
from agents.scripted import ScriptedZMPController
from rh1_env.gait import GaitParams
from rh1_env.gait.reference import generate_reference
from rh1_env.recorder import EpisodeRecorder, RerunRecorderWrapper, hull_rings, record_controller

WORLD = [
    "/world/floor",
    "/world/footprints",
    "/world/reference/zmp_path",
    "/world/robot/boxes",
    "/world/robot/cylinders",
    "/world/robot/spheres",
    "/world/robot/pelvis",
    "/world/cog",
    "/world/cog_trail",
    "/world/zmp",
    "/world/zmp_ref",
    "/world/support_polygon",
    "/world/forces/l_sole",
    "/world/forces/r_sole",
]
PLOTS = ["/plots/zmp", "/plots/cog", "/plots/force"]


def read(path) -> tuple[dict, dict, dict]:
    """Rows per entity (temporal and static) and the temporal chunks' record batches."""
    rows, static, batches = {}, {}, {}
    for ch in RrdReader(path).stream():
        d = static if ch.is_static else rows
        d[ch.entity_path] = d.get(ch.entity_path, 0) + ch.num_rows
        if not ch.is_static:
            batches.setdefault(ch.entity_path, []).append(ch.to_record_batch())
    return rows, static, batches


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    ref = generate_reference(GaitParams.from_yaml(None).replace(n_steps=3))
    sim = dyn.Simulator()
    ctl = ScriptedZMPController(sim, ref)
    ctl.reset_simulator()
    path = tmp_path_factory.mktemp("rec") / "walk.rrd"
    rec = EpisodeRecorder(path, reference=ref, contact_points=True)
    log = record_controller(ctl, rec)
    assert rec.close() == path
    return ref, log, path, sim


def test_scripted_walk_recording_has_every_entity_and_a_row_per_frame(walk) -> None:
    _, log, path, _ = walk
    rows, static, _ = read(path)
    n = len(log["t"])
    assert set(WORLD + PLOTS + ["/world/forces/points"]) <= set(rows) | set(static)
    for e in ["/world/floor", "/world/footprints", "/world/reference/zmp_path"]:
        assert static[e] == 1 and e not in rows
    for e in [
        "/world/robot/boxes",
        "/world/robot/cylinders",
        "/world/robot/spheres",
        "/world/robot/pelvis",
        "/world/cog",
        "/world/zmp_ref",
        "/world/forces/points",
        *PLOTS,
    ]:
        assert rows[e] == n, e
    assert rows["/world/zmp"] == int(log["zmp_valid"].sum())
    # a foot's force arrow exactly when it carries load; the polygon and the trail when they change
    assert 0 < rows["/world/forces/l_sole"] <= n and 0 < rows["/world/forces/r_sole"] <= n
    assert 1 <= rows["/world/support_polygon"] < n and 1 <= rows["/world/cog_trail"] < n


def test_logged_robot_matches_forward_kinematics(walk) -> None:
    _, log, path, sim = walk
    _, _, batches = read(path)
    rb = batches["/world/robot/boxes"][0]
    centers = rb.column(rb.schema.names.index("Boxes3D:centers"))
    m = sim.model
    boxes = [g for g in m.geometries if g.role == "visual" and g.kind == "box"]
    data = m.create_data()
    for k in (0, len(log["t"]) // 2, len(log["t"]) - 1):
        oMi = dyn.forward_kinematics(m, data, log["q"][k])
        expect = np.array([(oMi[g.body] @ g.placement)[:3, 3] for g in boxes])
        got = np.array(centers[k].as_py())
        np.testing.assert_allclose(got, expect, atol=2e-6)  # float32 in the file
    rb = batches["/world/forces/points"][0]
    origins = np.array(rb.column(rb.schema.names.index("Arrows3D:origins"))[-1].as_py())
    np.testing.assert_allclose(origins, sim.contact_positions(), atol=2e-6)  # every point, loaded or not


def test_plots_follow_the_reference_and_the_measurements(walk) -> None:
    ref, log, path, _ = walk
    _, _, batches = read(path)
    rb = batches["/plots/zmp"][0]
    vals = np.array(rb.column(rb.schema.names.index("Scalars:scalars")).to_pylist(), dtype=float)
    valid = log["zmp_valid"]
    np.testing.assert_allclose(vals[valid, 0], log["zmp"][valid, 0], atol=1e-12)
    assert np.all(np.isnan(vals[~valid, 0]))
    idx = [ref.index(t) for t in log["t"]]
    np.testing.assert_allclose(vals[:, 2], ref.zmp[idx, 0], atol=1e-12)


def test_support_polygon_hull_is_convex_and_holds_its_points() -> None:
    rng = np.random.default_rng(3)
    pts = rng.uniform(-1.0, 1.0, (50, 12, 2))
    mask = rng.uniform(size=(50, 12)) < 0.7
    out = np.zeros((50, 26, 2))
    lengths = np.zeros(50, np.int64)
    hull_rings(pts, mask, out, lengths)
    for k in range(50):
        p = pts[k, mask[k]]
        if len(p) < 3:
            assert lengths[k] == len(p)
            continue
        ring = out[k, : lengths[k]]
        np.testing.assert_array_equal(ring[0], ring[-1])
        edges = np.diff(ring, axis=0)
        for a, e in zip(ring[:-1], edges, strict=True):  # every point on the left of every edge
            assert np.all(e[0] * (p[:, 1] - a[1]) - e[1] * (p[:, 0] - a[0]) >= -1e-12)


def test_env_recordings_carry_the_reward_terms(tmp_path) -> None:
    warnings.filterwarnings("ignore")
    env = RerunRecorderWrapper(gym.make("Rh1Walk-v0"), tmp_path / "ep_{episode}.rrd")
    for seed in (0, 1):
        env.reset(seed=seed)
        for _ in range(12):
            env.step(np.zeros(env.action_space.shape))
    env.close()
    assert env.written == [tmp_path / "ep_0.rrd", tmp_path / "ep_1.rrd"]
    rows, _, _ = read(tmp_path / "ep_1.rrd")
    assert rows["/plots/reward"] == 13 and rows["/world/robot/boxes"] == 13
    env2 = gym.make("Rh1Walk-v0", render_mode="rerun", rerun_path=str(tmp_path / "r_{episode}.rrd"))
    env2.reset(seed=0)
    env2.step(np.zeros(env2.action_space.shape))
    assert env2.render() is None
    env2.close()
    assert read(tmp_path / "r_0.rrd")[0]["/plots/reward"] == 2


def test_bad_arguments_are_named() -> None:
    with pytest.raises(ValueError, match="sink"):
        EpisodeRecorder("x.rrd", sink="printer")
    with pytest.raises(ValueError, match="render_mode"):
        gym.make("Rh1Walk-v0", render_mode="human")
    with pytest.raises(RuntimeError, match="no frames"):
        EpisodeRecorder("x.rrd").close()


def test_cli_demo_and_view(tmp_path, capsys) -> None:
    """``rh1 demo`` (fixed gait and command schedule) and ``rh1 view`` (v1, v0) write their recordings and
    figures, counted by reading them back; an unknown policy is refused with its exact one line."""
    from agents.cli import main

    assert main(["demo", "--fixed-gait", "--steps", "2", "--out", str(tmp_path / "demo")]) == 0
    out = capsys.readouterr().out
    assert "no fall" in out and "rerun " in out
    for f in ("episode.rrd", "zmp_cog.png", "reaction_forces.png"):
        assert (tmp_path / "demo" / f).stat().st_size > 0
    # the default demo: the command schedule on Rh1Walk-v1; its recording holds commanded and measured velocity
    assert main(["demo", "--seconds", "7", "--out", str(tmp_path / "cmd")]) == 0
    out = capsys.readouterr().out
    assert "command schedule" in out and "no fall" in out
    assert (tmp_path / "cmd" / "velocity.png").stat().st_size > 10_000
    counts = read(tmp_path / "cmd" / "episode.rrd")[0]
    assert counts["/plots/velocity"] >= 300 and counts["/world/cog"] >= 300
    assert main(["view", "--policy", "random", "--episodes", "1", "--out", str(tmp_path / "view")]) == 0
    assert read(tmp_path / "view" / "episode_000.rrd")[0]["/world/cog"] >= 2  # Rh1Walk-v1 by default
    assert main(["view", "--env", "v0", "--policy", "scripted", "--episodes", "1", "--out", str(tmp_path / "v0")]) == 0
    assert read(tmp_path / "v0" / "episode_000.rrd")[0]["/world/cog"] >= 2
    with pytest.raises(SystemExit) as info:
        main(["view", "--policy", "no-such-policy"])
    assert info.value.code == (
        "rh1 view: error: --policy: 'no-such-policy' is neither zero, scripted, scripted:GAINS, random nor an "
        "existing checkpoint file"
    )


def test_scene_picture_is_drawn_from_the_recording(walk, tmp_path) -> None:
    from agents.scene import at, load, render

    _, log, path, _ = walk
    _, temporal = load(path)
    t = float(log["t"][len(log["t"]) // 2])
    np.testing.assert_allclose(
        at(temporal, "/world/cog", "Points3D:positions", t)[0], log["com"][len(log["t"]) // 2], atol=1e-6
    )
    assert at(temporal, "/world/cog", "Points3D:positions", -1.0) is None
    out = render(path, t, tmp_path / "scene.png")
    assert out.stat().st_size > 20_000
