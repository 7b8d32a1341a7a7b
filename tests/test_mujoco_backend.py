"""Cross-checks of our simulator and the MuJoCo backend (``rh1_env.mujoco_sim``) against each other and
against closed forms: a drop settling on the soles, a PD stance, a sliding robot, a free fall; and the
MuJoCo-backed Rh1Walk-v1 (issue 15)."""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

import gymnasium as gym  # noqa: E402

import dynamics as dyn  # noqa: E402
import rh1_env  # noqa: E402  (registers the environments)
from rh1_env.core import EnvConfigError  # noqa: E402
from rh1_env.mujoco_sim import MujocoBatchSimulator, direct_solref  # noqa: E402

G = 9.81
MASS = 50.0


def _sims(**floor):
    sims = {"ours": dyn.BatchSimulator(1), "mujoco": MujocoBatchSimulator(1)}
    for s in sims.values():
        if floor:
            s.set_floor(**floor)
    return sims


def _stand(s, kp=2000.0, kd=40.0, lift=0.0, v=None):
    s.set_pd_gains(kp, kd)
    q = s.standing_configuration()
    q[2] += lift
    s.reset_robot(0, q, v)
    return q


@pytest.mark.parametrize("stiffness", [1.0e5, 5.0e4])
def test_drop_on_soles_settles_to_the_same_height_and_weight(stiffness):
    """Dropped flat from 2 cm, the robot settles (PD holding home) to the same pelvis height in both (≤ 1 mm),
    with Σ f_z = m g, and its soles sink the closed-form static depth m g / (8 K_f) (the solref mapping)."""
    out = {}
    for name, s in _sims(stiffness=stiffness).items():
        q = _stand(s, lift=0.02)
        for _ in range(75):  # 1.5 s
            assert not s.step(None, 20, q[7:]).any()
        out[name] = (s.q[0, 2], s.measurements[0, 6], s.sole_poses()[0, :, 2].mean())
    sink = MASS * G / (8 * stiffness)
    for name, (_, fz, sole_z) in out.items():
        assert fz == pytest.approx(MASS * G, rel=3e-3), name
        assert -sole_z == pytest.approx(sink, rel=0.02), name
    assert abs(out["ours"][0] - out["mujoco"][0]) < 1e-3


def test_pd_stance_holds_the_same_pose():
    """2 s standing under the env's leg and arm gains: the same pelvis pose and joint angles in both."""
    leg = rh1_env.core.leg_mask(dyn.rh1_model())
    kp, kd = np.where(leg, 2000.0, 300.0), np.where(leg, 40.0, 6.0)
    qs = {}
    for name, s in _sims().items():
        q = _stand(s, kp, kd)
        for _ in range(100):
            s.step(None, 20, q[7:])
        qs[name] = s.q[0].copy()
    a, b = qs["ours"], qs["mujoco"]
    assert np.abs(a[:3] - b[:3]).max() < 1e-3
    assert np.abs(a[3:7] - b[3:7]).max() < 1e-3
    assert np.abs(a[7:] - b[7:]).max() < 2e-3


def test_sliding_robot_decelerates_at_mu_g():
    """Standing on a floor of μ = 0.1 and launched at 0.4 m/s, the whole robot slides: its COG decelerates at
    μ g (Coulomb, both simulators)."""
    mu = 0.1
    for name, s in _sims(friction=mu).items():
        v = np.zeros(27)
        v[0] = 0.4
        q = _stand(s, v=v)
        x = []
        for _ in range(250):
            s.step(None, 1, q[7:])
            x.append(s.com()[0, 0])
        vx = np.diff(x) / s.dt
        t = np.arange(len(vx)) * s.dt
        sel = (t > 0.05) & (t < 0.2)
        decel = -np.polyfit(t[sel], vx[sel], 1)[0]
        assert decel == pytest.approx(mu * G, rel=0.01), name


def test_free_fall_matches_the_closed_form():
    """1 m above the floor, no PD: the COG falls as semi-implicit Euler's exact discrete solution
    z_n = z_0 − g h² n (n + 1)/2 (both integrators), within g h t / 2 of ½ g t²."""
    for name, s in _sims().items():
        _stand(s, kp=0.0, kd=0.0, lift=1.0)
        z0 = s.com()[0, 2]
        n, h = 300, s.dt
        s.step(None, n)
        dz = z0 - s.com()[0, 2]
        assert dz == pytest.approx(G * h * h * n * (n + 1) / 2, rel=1e-9), name
        t = n * h
        assert abs(dz - 0.5 * G * t * t) <= 0.5 * G * h * t * 1.001, name


def test_mujoco_divergence_is_reported_and_state_kept():
    s = MujocoBatchSimulator(2)
    q = s.standing_configuration()
    v = np.zeros(27)
    v[6 + 12] = 2.0e3  # a knee at 2000 rad/s: beyond simulation.max_speed
    s.reset_robot(1, q, v)
    q1 = s.q[1].copy()
    diverged = s.step(None, 5, q[7:])
    assert diverged.tolist() == [False, True]
    assert np.array_equal(s.q[1], q1)
    assert np.all(np.isfinite(s.states))


def test_mujoco_bad_input_names_the_argument():
    s = MujocoBatchSimulator(1)
    with pytest.raises(ValueError, match="q_target"):
        s.step(None, 20, np.full(21, np.nan))
    with pytest.raises(ValueError, match=r"floor\.model"):
        MujocoBatchSimulator(1, config={"floor": {"model": "paper"}})
    with pytest.raises(ValueError, match="stiffness"):
        direct_solref(-1.0, 1.0, 1.0)
    with pytest.raises(EnvConfigError, match="backend"):
        gym.make("Rh1Walk-v1", backend="bullet")


def test_rh1walk_v1_on_mujoco_is_deterministic():
    """gym.make("Rh1Walk-v1", backend="mujoco") walks; the same seed gives the same numbers bit for bit."""
    runs = []
    for _ in range(2):
        env = gym.make("Rh1Walk-v1", backend="mujoco")
        obs, _ = env.reset(seed=5)
        trace = [obs]
        for _ in range(25):
            obs, _, term, _, _ = env.step(np.zeros(21, np.float32))
            trace.append(obs)
            assert not term
        runs.append(np.array(trace))
        env.close()
    assert np.all(np.isfinite(runs[0]))
    assert np.array_equal(runs[0], runs[1])


def test_eval_plays_both_simulators_in_one_table(tmp_path, capsys):
    """``rh1 eval --backend ours mujoco``: each controller on both simulators, the same seeds, one table."""
    from agents.cli import main as rh1

    assert (
        rh1(
            [
                "eval",
                "--policy",
                "zero",
                "--episodes",
                "1",
                "--seconds",
                "1",
                "--backend",
                "ours",
                "mujoco",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "| controller | condition | simulator |" in out
    assert "| zero | commands | ours | 9000–9000 |" in out
    assert "| zero | commands | mujoco | 9000–9000 |" in out


def test_mujoco_threads_do_not_change_the_numbers():
    """Robots stepped in threads (parallel) give the serial numbers bit for bit."""
    out = []
    for parallel in (False, True):
        s = MujocoBatchSimulator(3, parallel=parallel)
        s.set_pd_gains(2000.0, 40.0)
        q = s.standing_configuration()
        s.push("pelvis", [30.0, 0.0, 0.0], duration=0.05, robots=[1])
        for _ in range(5):
            s.step(np.zeros((4, 3, 21)), 20, np.broadcast_to(q[7:], (4, 3, 21)))
        out.append(s.states.copy())
    assert np.array_equal(out[0], out[1])
    assert not np.array_equal(out[0][0], out[0][1])  # the push moved robot 1 only
    assert np.array_equal(out[0][0], out[0][2])


NO_MUJOCO = """
import json, sys
tried = []
class NoMujoco:  # before anything is imported: `import mujoco` fails as on an install without it, and is noted
    def find_spec(self, name, path=None, target=None):
        if name == "mujoco" or name.startswith("mujoco."):
            tried.append(name)
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
sys.meta_path.insert(0, NoMujoco())
import gymnasium as gym
import numpy as np
import rh1_env
env = gym.make("Rh1Walk-v1")
env.reset(seed=3)
obs, reward, term, trunc, info = env.step(np.full(21, 0.01, np.float32))
out = {"tried": list(tried), "imported": sorted(m for m in sys.modules if m.split(".")[0] == "mujoco")}
out.update(obs=obs.tolist(), reward=float(reward), backend=type(env.unwrapped.core.sim).__name__)
try:
    gym.make("Rh1Walk-v1", backend="mujoco")
except ImportError as e:
    out["env_error"] = str(e)
from agents.cli import main
try:
    main(["view", "--backend", "mujoco", "--out", sys.argv[1]])
except SystemExit as e:
    out["cli_error"] = e.code
print(json.dumps(out))
"""


def test_core_env_works_without_mujoco(tmp_path):
    """MuJoCo stays optional. In a fresh interpreter where ``import mujoco`` fails (a meta-path finder installed
    before anything is imported, so a top-level ``import mujoco`` anywhere in ``rh1_env`` would fail too):
    importing rh1_env and building and stepping the env do not even try to import it (the documented promise;
    a guarded ``try: import mujoco`` would be caught too); Rh1Walk-v1 builds on ours and steps to the same
    observation and reward as here (mujoco installed; same seed, same action); backend="mujoco" says how to get
    it, from the env and as the CLI's one line."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    repo = Path(__file__).resolve().parents[1]
    env = {**__import__("os").environ, "PYTHONPATH": str(repo)}
    done = subprocess.run(
        [sys.executable, "-W", "ignore", "-c", NO_MUJOCO, str(tmp_path)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout.strip().splitlines()[-1])
    assert out["tried"] == [] and out["imported"] == []  # not even tried (a guarded import would be)
    assert out["backend"] == "BatchSimulator"
    here = gym.make("Rh1Walk-v1")
    here.reset(seed=3)
    obs, reward, *_ = here.step(np.full(21, 0.01, np.float32))
    assert np.array_equal(np.asarray(out["obs"], np.float32), obs) and out["reward"] == float(reward)
    promise = "backend='mujoco' needs the mujoco package: pip install 'rh1-walk[mujoco]' (or pip install mujoco)"
    assert out["env_error"] == promise
    assert out["cli_error"] == f"rh1 view: error: {promise}"


def test_both_backends_implement_the_physics_interface():
    """Every member of ``PhysicsBackend`` on both simulators, each method with the protocol's parameters."""
    import inspect

    from rh1_env.physics import PhysicsBackend, make_simulator

    members = sorted({*PhysicsBackend.__annotations__, *(n for n in vars(PhysicsBackend) if not n.startswith("_"))})
    assert {"states", "measurements", "step", "push", "zmp", "set_floor"} <= set(members)
    for backend in ("ours", "mujoco"):
        sim = make_simulator(backend, 2, parallel=False)
        assert isinstance(sim, PhysicsBackend), backend
        for name in members:
            assert hasattr(sim, name), f"{backend}: {name}"
            proto = getattr(PhysicsBackend, name, None)
            if inspect.isfunction(proto):
                want = list(inspect.signature(proto).parameters)
                have = list(inspect.signature(getattr(type(sim), name)).parameters)
                assert have[: len(want)] == want, f"{backend}.{name}{have} is not the interface's {want}"


def _contact_oracle(sim, r):
    """Σ f_z, ZMP, each foot's force and whether a non-foot body pushes, from MuJoCo's ``mj_contactForce``
    per contact, summed here in Python (the oracle of the compiled sums in ``MujocoBatchSimulator``)."""
    m, d, f6 = sim.mjmodel, sim._data[r], np.zeros(6)
    feet, fz, zmp, non_foot = np.zeros((2, 3)), 0.0, np.zeros(3), False
    for i in range(d.ncon):
        mujoco.mj_contactForce(m, d, i, f6)
        fw = d.contact[i].frame.reshape(3, 3).T @ f6[:3]
        if fw[2] <= 0.0:
            continue
        fz += fw[2]
        zmp += fw[2] * d.contact[i].pos
        foot = sim._foot_of_body[m.geom_bodyid[d.contact[i].geom2]]
        if foot >= 0:
            feet[foot] += fw
        else:
            non_foot = True
    return feet, fz, zmp, non_foot


def _check_against_oracle(sim, r):
    from dynamics.simulator import MEAS_FEET, MEAS_FZ, MEAS_ZMP

    feet, fz, zmp, non_foot = _contact_oracle(sim, r)
    meas = sim.measurements[r]
    np.testing.assert_allclose(meas[MEAS_FEET : MEAS_FEET + 6], feet.ravel(), rtol=1e-12, atol=1e-9)
    assert meas[MEAS_FZ] == pytest.approx(fz, rel=1e-12, abs=1e-9)
    if fz > 0.0:
        np.testing.assert_allclose(meas[MEAS_ZMP : MEAS_ZMP + 3], zmp / fz, rtol=1e-12, atol=1e-12)
    assert sim.non_foot_contact()[r] == non_foot
    return non_foot


def test_mujoco_measurements_match_mj_contact_force():
    """The compiled contact sums (Σ f_z, ZMP, each foot's force, a non-foot contact) against MuJoCo's own
    ``mj_contactForce`` per contact, on a walk under random targets and pushes and on a robot lying on
    its side; the recorder's per-point forces add up to each foot's force."""
    from dynamics.simulator import MEAS_FEET
    from rh1_env.command_env import Rh1WalkV1VectorEnv

    env = Rh1WalkV1VectorEnv(
        4, backend="mujoco", action_mode="pose", push_impulse=(15.0, 25.0), push_interval=(0.5, 1.0)
    )
    env.reset(seed=7)
    sim, rng, checked = env.core.sim, np.random.default_rng(0), 0
    for _ in range(60):
        env.step(rng.uniform(-0.4, 0.4, env.action_space.shape))
        for r, d in enumerate(sim._data):
            _check_against_oracle(sim, r)
            checked += d.ncon
    assert checked > 300  # the walk kept contacts to check (falls end episodes: the robots restart)
    cf = sim.contact_force
    for foot in range(2):
        np.testing.assert_allclose(
            cf[:, sim.contacts.foot == foot].sum(axis=1),
            sim.measurements[:, MEAS_FEET + 3 * foot : MEAS_FEET + 3 * foot + 3],
            rtol=1e-12,
            atol=1e-9,
        )
    s = MujocoBatchSimulator(1)  # lying on its side: arm, hip and leg links on the floor
    q = s.standing_configuration()
    q[2], q[3:7] = 0.2, [np.sin(np.pi / 4), 0.0, 0.0, np.cos(np.pi / 4)]
    s.reset_robot(0, q)
    s.step(None, 200)
    assert s.contact_count() > 0 and _check_against_oracle(s, 0)
