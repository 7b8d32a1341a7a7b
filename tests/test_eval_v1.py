"""rh1 eval on Rh1Walk-v1 (agents/eval_v1.py): episodes are independent of the batch they run in, the
tracking metrics against direct measurements, bad arguments."""

from __future__ import annotations

import numpy as np
import pytest

from agents.cli import main as rh1
from agents.eval_v1 import play
from rh1_env.gait import GaitParams


def test_an_episode_gives_the_same_numbers_alone_and_in_a_batch() -> None:
    both = play("scripted", [21, 22], seconds=4.0)
    alone = play("scripted", [22], seconds=4.0)
    for key, val in alone.items():
        np.testing.assert_array_equal(both[key][1:], val, err_msg=key)


def test_metrics_on_a_standing_robot() -> None:
    """A zero command for the whole episode: no walking time (no velocity error), the robot stands on its
    reference (COG RMS of millimetres), and the energy is the PD's holding work only."""
    r = play("scripted", [5], seconds=3.0, command_zero_probability=1.0, command_interval=(100.0, 100.0))
    assert not r["fell"][0]
    assert np.isnan(r["velocity_error"][0])
    assert np.sqrt(r["ec"][0] / r["ne"][0]) < 0.01
    assert r["zn"][0] == 0  # never in single support


def test_fall_time_is_after_the_toppling_push() -> None:
    """The zero action stands still on a zero command; an 80 N·s shove (1.6 m/s on 50 kg) at 0.5 s topples it:
    each episode falls, after the push and within the episode, and ``fall_s`` is NaN exactly where none fell."""
    still = {"command_zero_probability": 1.0, "command_interval": (100.0, 100.0)}
    r = play("zero", [3, 4], seconds=3.0, push_impulse=(80.0, 80.0), push_interval=(0.5, 0.5), **still)
    assert r["fell"].all()
    assert np.all((r["fall_s"] > 0.5) & (r["fall_s"] <= 3.0)), r["fall_s"]
    calm = play("zero", [3], seconds=1.0, **still)
    assert not calm["fell"][0] and np.isnan(calm["fall_s"][0])


def test_cli_runs_and_rejects_bad_arguments(tmp_path, capsys) -> None:
    """``rh1 eval`` writes one row per controller and condition (here one: zero on the default ``commands``)
    holding the episodes asked for, whose falls are those of ``play`` on the same seeds (the default first seed
    9000); an unknown policy and an unknown condition are refused with their exact one-line messages."""
    import csv

    assert rh1(["eval", "--policy", "zero", "--episodes", "2", "--seconds", "1", "--out", str(tmp_path)]) == 0
    with open(tmp_path / "results.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    direct = play("zero", [9000, 9001], seconds=1.0)
    assert [(r["controller"], r["condition"], r["episodes"], r["seeds"]) for r in rows] == [
        ("zero", "commands", "2", "9000–9001")
    ]
    assert int(rows[0]["falls"]) == int(direct["fell"].sum())
    capsys.readouterr()
    with pytest.raises(SystemExit) as info:
        rh1(["eval", "--policy", "no_such_policy", "--episodes", "1", "--seconds", "1", "--out", str(tmp_path)])
    assert info.value.code == (
        "rh1 eval: error: --policy: 'no_such_policy' is neither zero, scripted, scripted:GAINS, random nor an "
        "existing checkpoint file"
    )
    capsys.readouterr()
    with pytest.raises(SystemExit) as info:
        rh1(["eval", "--conditions", "moon", "--out", str(tmp_path)])
    assert info.value.code == 2
    assert capsys.readouterr().err.splitlines()[-1] == (
        "rh1 eval --env v1: error: argument --conditions: invalid choice: 'moon' (choose from 'commands', "
        "'pushes', 'floor')"
    )


def test_two_runs_final_models_get_two_rows(tmp_path) -> None:
    """Two runs' ``final_model.pt`` share a stem: each keeps its own row (labelled by its folder), not the last
    one alone; the same controller twice is refused, named."""
    from agents.eval_v1 import labels

    a, b = "runs/rsl_a/final_model.pt", "runs/rsl_b/final_model.pt"
    got = labels([a, b, "runs/rsl_a/model_100.pt", "scripted"])
    assert got == {
        "rsl_a/final_model": a,
        "rsl_b/final_model": b,
        "model_100": "runs/rsl_a/model_100.pt",
        "scripted": "scripted",
    }
    with pytest.raises(ValueError, match="more than once"):
        labels([a, a])
    with pytest.raises(SystemExit, match=r"^rh1 eval: error: --policy names \['zero'\] more than once$"):
        rh1(["eval", "--policy", "zero", "zero", "--episodes", "1", "--seconds", "1", "--out", str(tmp_path)])


def _arc(vx: float, vy: float, wz: float, T: int, dt: float, sway: float = 0.0, stride: float = 1.7):
    """A COG that follows (vx, vy, ωz) exactly (closed form: velocity R(ψ) (vx, vy), ψ = ωz t), plus a lateral
    sway of amplitude ``sway`` in the heading frame with period ``stride`` (zero mean over a stride)."""
    t = np.arange(T + 1) * dt
    psi = wz * t
    if abs(wz) > 0:
        x = (vx * np.sin(psi) + vy * (np.cos(psi) - 1.0)) / wz
        y = (vx * (1.0 - np.cos(psi)) + vy * np.sin(psi)) / wz
    else:
        x, y = vx * t, vy * t
    s = sway * np.sin(2 * np.pi * t / stride)
    com = np.stack([x - np.sin(psi) * s, y + np.cos(psi) * s], axis=1)
    return com, psi, np.tile([vx, vy, wz], (T + 1, 1))


def test_window_errors_on_closed_form_arcs() -> None:
    """A robot on the arc of its command scores 0 in the heading measure; the chord measure counts it short by
    1 − sin(ωT/2)/(ωT/2) of its speed (T the window), the closed form of a chord against its arc (and turned by
    the half step between its mid-window heading and the window's middle)."""
    from agents.eval_v1 import window_errors

    dt, W = 0.02, 85
    Tw = W * dt
    for vx, vy, wz in ((0.3, 0.0, 0.4), (0.1, 0.1, -0.3), (0.2, 0.0, 0.0), (0.0, 0.0, 0.4)):
        com, psi, cmd = _arc(vx, vy, wz, 400, dt)
        _, ev, ew = window_errors(com, psi, cmd, 400, W, dt)
        assert max(ev) < 1e-5 and max(ew) < 1e-12, (vx, vy, wz)
        _, evc, _ = window_errors(com, psi, cmd, 400, W, dt, "chord")
        half = 0.5 * wz * Tw
        f = np.sin(half) / half if half else 1.0
        off = wz * 0.5 * dt  # W is odd: its mid-window heading is half a step from the middle
        chord = f * np.array([np.cos(off) * vx + np.sin(off) * vy, -np.sin(off) * vx + np.cos(off) * vy])
        np.testing.assert_allclose(evc, np.hypot(*(chord - [vx, vy])), atol=1e-9)
        assert abs(np.mean(evc) - (1.0 - f) * np.hypot(vx, vy)) < 0.0002
    # a sway of ±3 cm over each stride: cancels in the heading measure on a turning walk, not in the chord
    com, psi, cmd = _arc(0.0, 0.0, 0.4, 400, dt, sway=0.03)
    _, ev, _ = window_errors(com, psi, cmd, 400, W, dt)
    _, evc, _ = window_errors(com, psi, cmd, 400, W, dt, "chord")
    assert max(ev) < 1e-3 < 0.005 < np.mean(evc)
    # a robot that stands while told to walk is off by its whole command in both
    still = np.zeros((101, 2))
    for measure in ("heading", "chord"):
        _, ev, _ = window_errors(still, np.zeros(101), np.tile([0.2, 0.0, 0.0], (101, 1)), 100, W, dt, measure)
        np.testing.assert_allclose(ev, 0.2)
    with pytest.raises(ValueError, match="measure"):
        window_errors(still, np.zeros(101), np.zeros((101, 3)), 100, W, dt, "mean")


def test_set_gives_every_controller_the_settings_and_a_checkpoint_refuses_others(tmp_path) -> None:
    """``rh1 eval --set``: the scripted controller on a 0.4 s single support plays what ``play`` with the same
    keyword arguments plays (and not the default rhythm's episode); a checkpoint trained on the 0.4 s rhythm plays
    on it without ``--set`` (its run config carries it) and refuses another rhythm by name."""
    import json
    import re
    from pathlib import Path

    timing = {"t_single": 0.4, "t_double": 0.15, "min_t_single": 0.4}
    args = ["eval", "--policy", "scripted", "--episodes", "1", "--seconds", "3", "--seed", "40", "--out", str(tmp_path)]
    assert rh1([*args, "--set", *(f"gait_timing.{k}={v}" for k, v in timing.items())]) == 0
    row = json.loads((tmp_path / "results.json").read_text())[0]
    fast, slow = play("scripted", [40], seconds=3.0, gait_timing=timing), play("scripted", [40], seconds=3.0)
    assert row["energy_per_m"] == pytest.approx(float(fast["energy"][0] / fast["path"][0]), rel=1e-12)
    assert fast["energy"][0] != slow["energy"][0]
    policy = str(Path(__file__).resolve().parents[1] / "agents" / "pretrained" / "rsl_residual_step_fast.pt")
    assert rh1(["eval", "--policy", policy, "--episodes", "1", "--seconds", "1", "--out", str(tmp_path)]) == 0
    refused = (
        rf"^rh1 eval: error: {re.escape(policy)}: the policy was trained with gait_timing = \{{'t_single': 0\.4, "
        r"'t_double': 0\.15, 'min_t_single': 0\.4\}, the env has \{'t_single': 0\.5, 'min_t_single': 0\.5\}"
    )
    with pytest.raises(SystemExit, match=refused):
        rh1(
            [
                "eval",
                "--policy",
                policy,
                "--episodes",
                "1",
                "--seconds",
                "1",
                "--out",
                str(tmp_path),
                "--set",
                "gait_timing.t_single=0.5",
                "gait_timing.min_t_single=0.5",
            ]
        )
    # the same rhythm written without t_double (configs/gait.yaml's 0.15 s, the run's) is the same rhythm
    assert GaitParams.from_yaml().t_double == timing["t_double"]
    same = ["--set", "gait_timing.t_single=0.4", "gait_timing.min_t_single=0.4"]
    assert rh1(["eval", "--policy", policy, "--episodes", "1", "--seconds", "1", "--out", str(tmp_path), *same]) == 0


def test_settings_note_names_what_differs_from_configs_sim_yaml() -> None:
    """A policy trained on other simulator settings plays on them, and its table row says which."""
    from agents.eval_v1 import settings_note

    assert settings_note(None) == ""
    assert settings_note({"simulation": {"dt": 1.0e-3}, "floor": {"stiffness": 1.0e5}}) == ""  # the defaults
    fine = {"simulation": {"dt": 5.0e-4}, "floor": {"tangential_stiffness": 3.0e6, "tangential_damping": 500.0}}
    assert settings_note(fine) == " (dt 0.5 ms, K_t 3e+06 N/m, D_t 500 N·s/m)"
    assert settings_note(fine, "mujoco") == " (dt 0.5 ms)"  # MuJoCo's friction has no anchor spring
    other = {"floor": {"friction": 0.5}, "simulation": {"integrator": "rk4"}}
    assert settings_note(other) == " (μ 0.5, integrator rk4)"


def test_wrap_angle_against_the_closed_form() -> None:
    """wrap_angle (the heading offsets' wrap) against θ − 2π round(θ / 2π): equal on (−π, π) and 2π-periodic, so a
    heading offset of 350° reads −10°, not 350° (breakdown's heading column would otherwise count whole turns)."""
    from rh1_env.command_core import wrap_angle

    theta = np.linspace(-3.1, 3.1, 63)
    for k in (-3, -1, 0, 1, 4):
        np.testing.assert_allclose(wrap_angle(theta + 2.0 * np.pi * k), theta, atol=1e-12)
    x = np.array([-7.0, -4.0, 4.0, 10.0])
    np.testing.assert_allclose(wrap_angle(x), x - 2.0 * np.pi * np.round(x / (2.0 * np.pi)), atol=1e-12)


def test_breakdown_heading_offset_is_small_for_the_scripted_controller() -> None:
    """command_eval --breakdown's heading column, |ψ − ψ_ref| over each window: the scripted controller
    holds its pelvis on the reference's heading (0.007 rad measured over 20 episodes), while turning
    commands of up to 0.4 rad/s move both headings by radians in 8 s. A sign or frame error in either
    heading would show as an offset of the order of the turn itself."""
    from agents.command_eval import breakdown

    rows = breakdown("scripted", episodes=2, seed=500, seconds=8.0)
    assert rows[0]["since"] == "all"
    for r in rows:
        assert 0.0 <= r["heading"] < 0.03, r
        assert r["clipped"] == 0.0, r  # the scripted controller's residual is zero


def test_breakdown_clipped_share_counts_actions_beyond_the_bound() -> None:
    """The saturation column against the policy's own outputs: rsl_scratch_fine_e3m2_mixed.pt's Gaussian
    means lie beyond ±1 in about 70 % of their components (most of them by 2-5), while the env clips at ±1;
    a column taken after the clip would read 0 (and one that counted |a| ≥ 0 would read 100 %)."""
    from pathlib import Path

    from agents.command_eval import breakdown

    policy = str(Path(__file__).resolve().parents[1] / "agents" / "pretrained" / "rsl_scratch_fine_e3m2_mixed.pt")
    rows = breakdown(policy, episodes=2, seed=500, seconds=4.0)
    assert 0.4 < rows[0]["clipped"] < 0.95, rows[0]


def test_default_policies_are_shipped_checkpoints_with_their_run_configs() -> None:
    """``rh1 eval``'s defaults name checkpoints that are in agents/pretrained, each with the run config beside it
    that sets the env it plays in; a renamed or missing file would drop it from the defaults without a word."""
    from pathlib import Path

    from agents.eval_v1 import DEFAULT_POLICIES, SHIPPED

    learned = [Path(p) for p in DEFAULT_POLICIES[2:]]
    assert DEFAULT_POLICIES[:2] == ["scripted", "zero"]
    assert sorted(p.stem for p in learned) == sorted(SHIPPED)
    for p in learned:
        assert p.parent.name == "pretrained" and p.is_file() and p.with_suffix(".yaml").is_file(), p
