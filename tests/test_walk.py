"""The reference gait (whole-body IK on the preview-control COG) and the scripted walk on the
full multibody robot. Oracles: forward kinematics and RNEA of ``dynamics`` (checked against
Pinocchio elsewhere), the URDF limits, and the contact forces the simulator measures."""

from __future__ import annotations

import numpy as np
import pytest

import dynamics as dyn
from agents.scripted import ScriptedZMPController, evaluate_walk
from rh1_env.gait import GaitParams
from rh1_env.gait.feedforward import contact_consistent_feedforward
from rh1_env.gait.reference import generate_reference, multibody_zmp, sole_transforms


@pytest.fixture(scope="module")
def rh1() -> dyn.Model:
    return dyn.rh1_model()


@pytest.fixture(scope="module")
def six_steps(rh1: dyn.Model):
    return generate_reference(GaitParams.from_yaml().replace(n_steps=6), rh1)


def test_ik_reaches_cog_and_foot_targets_to_1mm(rh1: dyn.Model, six_steps) -> None:
    ref = six_steps
    data = rh1.create_data()
    soles = {"l_sole": sole_transforms(ref.left), "r_sole": sole_transforms(ref.right)}
    worst_com = worst_foot = worst_rot = 0.0
    for k in range(0, len(ref), 3):
        com = dyn.center_of_mass(rh1, data, ref.q[k])
        worst_com = max(worst_com, float(np.linalg.norm(com - ref.com[k])))
        for name, target in soles.items():
            g = data.oMf[rh1.frame_id(name)]
            worst_foot = max(worst_foot, float(np.linalg.norm(g[:3, 3] - target[k, :3, 3])))
            worst_rot = max(worst_rot, float(np.linalg.norm(dyn.lie.log_so3(target[k, :3, :3] @ g[:3, :3].T))))
    assert worst_com <= 1e-3 and worst_foot <= 1e-3 and worst_rot <= 1e-3, (worst_com, worst_foot, worst_rot)


def test_reference_joint_angles_stay_inside_the_urdf_limits(rh1: dyn.Model, six_steps) -> None:
    qj = six_steps.joint_positions
    assert np.all(qj >= rh1.q_lower) and np.all(qj <= rh1.q_upper)
    assert np.all(np.isfinite(six_steps.v)) and np.abs(six_steps.joint_velocities).max() < rh1.velocity_limit.min()


def test_whole_body_zmp_of_the_reference_follows_the_zmp_reference(rh1: dyn.Model, six_steps) -> None:
    """After the two-stage preview, the multibody ZMP (from RNEA) of the pattern is within 1 cm."""
    err = np.linalg.norm(multibody_zmp(rh1, six_steps.q, six_steps.v, six_steps.a) - six_steps.zmp, axis=1)
    assert err.max() <= 0.01 and np.sqrt((err**2).mean()) <= 0.004, (err.max(), np.sqrt((err**2).mean()))


def test_feedforward_balances_the_floating_base(rh1: dyn.Model, six_steps) -> None:
    """In single support, τ_ff and the stance-foot wrench F make M a + h exactly: check with the
    simulator's own forward dynamics (ABA) that the base gets the reference acceleration."""
    ref = six_steps
    tau = contact_consistent_feedforward(rh1, ref)
    data = rh1.create_data()
    k = int(np.flatnonzero(ref.phase == 1)[10])  # left stance
    q, v, a = ref.q[k], ref.v[k], ref.a[k]
    b = dyn.rnea(rh1, data, q, v, a).copy()
    J = dyn.frame_jacobian(rh1, data, q, "l_sole").copy()
    F = np.linalg.solve(J[:, :6].T, b[:6])
    # F as a body wrench on the left foot's body, in its frame about its origin:
    g = dyn.forward_kinematics(rh1, data, q)[rh1.body_id("l_sole")].copy()
    p_sole = data.oMf[rh1.frame_id("l_sole"), :3, 3]
    f_w, t_w = F[:3], F[3:] + np.cross(p_sole - g[:3, 3], F[:3])
    fext = np.zeros((rh1.nbodies, 6))
    fext[rh1.body_id("l_sole")] = np.concatenate([g[:3, :3].T @ f_w, g[:3, :3].T @ t_w])
    acc = dyn.aba(rh1, data, q, v, np.concatenate([np.zeros(6), tau[k]]), fext)
    assert np.abs(acc - a).max() <= 1e-6 * max(1.0, np.abs(a).max())


def test_the_default_20_step_gait_is_generated_and_reached(rh1: dyn.Model) -> None:
    """configs/gait.yaml's 20 steps (its wall-clock time is benchmarks/bench_gait.py's): 20 steps + the 3 initial
    and closing footsteps; forward kinematics of q every 40 samples meets the COG and sole targets within 1 mm;
    the walk ends at rest with the COG over the mid-point of the final feet (within 2 mm)."""
    ref = generate_reference(GaitParams.from_yaml(), rh1)
    assert len(ref.plan.footsteps) == 20 + 3
    data = rh1.create_data()
    soles = {"l_sole": sole_transforms(ref.left), "r_sole": sole_transforms(ref.right)}
    worst = 0.0
    for k in range(0, len(ref), 40):
        worst = max(worst, float(np.linalg.norm(dyn.center_of_mass(rh1, data, ref.q[k]) - ref.com[k])))
        for name, target in soles.items():
            worst = max(worst, float(np.linalg.norm(data.oMf[rh1.frame_id(name), :3, 3] - target[k, :3, 3])))
    assert worst <= 1e-3, worst
    mid = 0.5 * (ref.left[-1, :2] + ref.right[-1, :2])
    assert np.linalg.norm(ref.com[-1, :2] - mid) <= 2e-3
    assert np.abs(ref.v[-1]).max() <= 1e-2


def test_scripted_controller_walks_six_steps(six_steps) -> None:
    sim = dyn.Simulator()
    ctl = ScriptedZMPController(sim, six_steps)
    ctl.reset_simulator()
    log = ctl.run()
    m = evaluate_walk(six_steps, log)
    print(m.summary())
    assert not m.fell
    assert m.distance >= 0.95 * m.reference_distance
    assert m.zmp_in_support >= 0.98
    assert m.zmp_rms <= 0.025
    assert m.com_rms <= 0.02
    # Fig. 10: well inside single support (0.1 s from its ends) one foot carries the whole robot
    idx = np.array([six_steps.index(t) for t in log["t"]])
    ph = six_steps.phase
    n = round(0.1 / six_steps.dt)
    mid = (ph[np.clip(idx - n, 0, None)] == ph[idx]) & (ph[np.clip(idx + n, None, len(ph) - 1)] == ph[idx])
    fz = log["foot_fz"]
    assert np.all(fz[mid & (ph[idx] == 1), 1] == 0.0) and np.all(fz[mid & (ph[idx] == 2), 0] == 0.0)
    both = fz[mid & (ph[idx] != 0)].sum(axis=1)
    assert np.abs(both / (dyn.rh1_model().total_mass * 9.81) - 1.0).max() < 0.1


def test_scripted_controller_turns_90_degrees_in_9_steps(rh1: dyn.Model) -> None:
    ref = generate_reference(GaitParams.from_yaml().replace(n_steps=9, turn_per_step=float(np.pi / 18)), rh1)
    sim = dyn.Simulator()
    ctl = ScriptedZMPController(sim, ref)
    ctl.reset_simulator()
    m = evaluate_walk(ref, ctl.run())
    print(m.summary())
    assert not m.fell
    assert abs(np.degrees(m.final_yaw) - 90.0) < 5.0
    assert m.zmp_in_support >= 0.98


def test_the_walk_script_prints_its_numbers_and_writes_the_figures(tmp_path, capsys) -> None:
    """``python -m agents.walk`` (the numbers and the docs' figures), on a short walk."""
    from agents.walk import main

    assert main(["--steps", "3", "--no-turn", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "no fall" in out and "ZMP RMS" in out
    for name in ("zmp_cog.png", "reaction_forces.png"):
        png = (tmp_path / name).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
