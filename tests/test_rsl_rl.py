"""The rsl_rl path: the VecEnv adapter over the native Rh1Walk-v1 against the vector env itself, a few
iterations of OnPolicyRunner, checkpoints, resume, the policy loaded for evaluation, bad configs."""

from __future__ import annotations

import csv

import numpy as np
import pytest
import torch
import yaml

pytest.importorskip("rsl_rl")

from agents.train_rsl import RslRlPolicy, load_config, saved_checkpoints, train
from rh1_env.command_env import Rh1WalkV1VectorEnv
from rh1_env.rsl_rl_env import PRIVILEGED_SIZE, ConcatVecEnv, RslRlVecEnv, group_sim_config, make_groups, make_mixed

TINY = {
    "seed": 3,
    "n_envs": 4,
    "max_iterations": 2,
    "max_episode_length": 40,
    "torch_threads": 1,
    "env": {"action_mode": "pose", "feedforward": False, "residual_scale": 0.5, "reference_init": [0.0, 2.0]},
    "runner": {
        "num_steps_per_env": 8,
        "save_interval": 1,
        "obs_groups": {"actor": ["policy"], "critic": ["critic"]},
        "algorithm": {"class_name": "PPO", "num_learning_epochs": 1, "num_mini_batches": 2},
        "actor": {
            "class_name": "MLPModel",
            "hidden_dims": [16],
            "obs_normalization": True,
            "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": 0.3},
        },
        "critic": {"class_name": "MLPModel", "hidden_dims": [16], "obs_normalization": True},
    },
}


def test_adapter_gives_the_vector_envs_numbers_and_rsl_rls_extras() -> None:
    """Observations and rewards are those of Rh1WalkV1VectorEnv (same seed, same actions); the critic group
    adds the privileged state; time-outs at max_episode_length reset the robot and are flagged."""
    env = RslRlVecEnv(3, seed=11, max_episode_length=25)
    ref = Rh1WalkV1VectorEnv(3, max_episode_steps=None, autoreset_mode="SameStep")
    obs_ref, _ = ref.reset(seed=11)
    obs = env.get_observations()
    assert obs["policy"].shape == (3, 105) and obs["critic"].shape == (3, 105 + PRIVILEGED_SIZE)
    np.testing.assert_array_equal(obs["policy"].numpy(), obs_ref)
    rng = np.random.default_rng(0)
    for t in range(1, 26):
        a = rng.uniform(-0.2, 0.2, (3, 21))
        obs, rew, done, extras = env.step(torch.as_tensor(a, dtype=torch.float32))
        obs_ref, rew_ref, term, _, _ = ref.step(a.astype(np.float32).astype(np.float64))
        if t < 25:
            np.testing.assert_array_equal(obs["policy"].numpy(), obs_ref)
            np.testing.assert_allclose(rew.numpy(), rew_ref, rtol=1e-6)
            np.testing.assert_array_equal(done.numpy(), term)
    assert extras["time_outs"].all() and done.all()  # the time limit, 25 steps, for every robot
    assert (env.episode_length_buf == 0).all()
    assert set(extras["final_obs"].keys()) == {"policy", "critic"}
    assert "/reward/velocity" in extras["log"]


def test_a_few_iterations_checkpoint_resume_and_the_policy_acts(tmp_path) -> None:
    run = train(dict(TINY), name="tiny", out=tmp_path, progress=False)
    for f in ("config.yaml", "curve.csv", "final_model.pt", "model_0.pt", "model_1.pt", "rsl_rl.log"):
        assert (run / f).exists(), f
    assert list(run.glob("events.out.tfevents.*")), "TensorBoard scalars"
    rows = list(csv.DictReader(open(run / "curve.csv")))
    assert [int(r["iteration"]) for r in rows] == [0, 1]
    # the same seed trains the same numbers (CPU torch, one thread)
    again = train(dict(TINY), name="again", out=tmp_path, progress=False)
    assert torch.equal(
        torch.load(run / "final_model.pt")["actor_state_dict"]["mlp.0.weight"],
        torch.load(again / "final_model.pt")["actor_state_dict"]["mlp.0.weight"],
    )
    # resume: two more iterations after the checkpoint's, the curve goes on
    train(dict(TINY), name="tiny", out=tmp_path, resume=run / "model_1.pt", progress=False)
    rows = list(csv.DictReader(open(run / "curve.csv")))
    assert [int(r["iteration"]) for r in rows] == [0, 1, 2, 3]
    assert float(rows[2]["wall_s"]) > float(rows[1]["wall_s"])
    # resume the earlier checkpoint again: the rows learnt after it (iterations 2-3 of the first resume) are
    # dropped, not left in front of the new 2-3; wall time and env steps count on from iteration 1's row
    train(dict(TINY), name="tiny", out=tmp_path, resume=run / "model_1.pt", progress=False)
    again_rows = list(csv.DictReader(open(run / "curve.csv")))
    assert [int(r["iteration"]) for r in again_rows] == [0, 1, 2, 3]
    assert again_rows[:2] == rows[:2]
    per_iter = TINY["runner"]["num_steps_per_env"] * TINY["n_envs"]
    assert int(again_rows[2]["env_steps"]) == int(rows[1]["env_steps"]) + per_iter
    assert float(rows[1]["wall_s"]) < float(again_rows[2]["wall_s"])
    pol = RslRlPolicy(run / "final_model.pt")
    a = pol(np.zeros((5, 105)))
    assert a.shape == (5, 21) and np.all(np.isfinite(a))
    np.testing.assert_allclose(pol(np.zeros(105)), a[0], atol=1e-5)  # one row vs a batch: float32 products


def test_saved_checkpoints_are_those_with_a_curve_row(tmp_path) -> None:
    """The checkpoints the benchmarks play against the training clock: by iteration (9 before 100, not by name),
    only those with a ``curve.csv`` row, a DAgger phase's ``teacher/`` students only when asked; a missing or empty
    curve and a run without a usable checkpoint are named."""
    run = tmp_path / "r"
    with pytest.raises(ValueError, match=r"r: no curve\.csv"):
        saved_checkpoints(run)
    (run / "teacher").mkdir(parents=True)
    (run / "curve.csv").write_text("iteration,wall_s,env_steps,mean_return,mean_length,fell,episodes\n")
    with pytest.raises(ValueError, match="has no rows"):
        saved_checkpoints(run)
    (run / "curve.csv").write_text(
        "iteration,wall_s,env_steps,mean_return,mean_length,fell,episodes\n"
        + "".join(f"{i},{i * 0.5},{i * 64},,,,0\n" for i in (5, 9, 100))
    )
    for name in ("model_100.pt", "model_9.pt", "model_7.pt", "model_best.pt", "teacher/model_5.pt"):
        (run / name).touch()
    rows, saved = saved_checkpoints(run)
    assert [(it, p.name) for it, p in saved] == [(9, "model_9.pt"), (100, "model_100.pt")]  # 7 has no row
    assert float(rows[100]["wall_s"]) == 50.0 and int(rows[9]["env_steps"]) == 576
    assert [(it, p.parent.name) for it, p in saved_checkpoints(run, teacher=True)[1]] == [
        (5, "teacher"),
        (9, "r"),
        (100, "r"),
    ]
    for name in ("model_100.pt", "model_9.pt"):
        (run / name).unlink()
    with pytest.raises(ValueError, match=r"r: no model_<iteration>\.pt whose iteration is in curve\.csv"):
        saved_checkpoints(run)


def test_minutes_overrides_max_minutes(tmp_path) -> None:
    """``--minutes``: the run stops at the first iteration past it and keeps its model; a bad value is named."""
    run = train({**TINY, "max_iterations": 50}, name="short", out=tmp_path, progress=False, minutes=1e-6)
    rows = list(csv.DictReader(open(run / "curve.csv")))
    assert [int(r["iteration"]) for r in rows] == [0]
    assert (run / "final_model.pt").exists()
    with pytest.raises(ValueError, match="minutes must be a positive"):
        train(dict(TINY), name="bad", out=tmp_path, progress=False, minutes=-1.0)
    # the same through the CLI; a trainer without it says so
    from agents.cli import main as rh1

    (tmp_path / "tiny.yaml").write_text(yaml.safe_dump({**TINY, "max_iterations": 50}))
    args = ["train", "--trainer", "rsl_rl", "--config", str(tmp_path / "tiny.yaml"), "--name", "cli"]
    assert rh1([*args, "--out", str(tmp_path), "--minutes", "1e-6", "--no-progress"]) == 0
    assert len(list(csv.DictReader(open(tmp_path / "cli" / "curve.csv")))) == 1
    with pytest.raises(SystemExit, match="--minutes is for --trainer rsl_rl"):
        rh1(["train", "--trainer", "sb3", "--minutes", "1"])


def test_a_mixed_batch_gives_each_robot_the_numbers_of_its_own_simulators_batch() -> None:
    """make_mixed(5, 2): robots 0-2 on ours, 3-4 on MuJoCo, one VecEnv. Against two plain batches of 5 (one per
    simulator, same seed, same actions): each robot of the mixed batch has, bit for bit, the observations,
    rewards, dones, time-outs and final observations of the same robot in its simulator's batch."""
    pytest.importorskip("mujoco")
    n, k, T = 5, 2, 12
    mixed = make_mixed(n, k, seed=21, max_episode_length=T - 2)
    assert isinstance(mixed, ConcatVecEnv) and mixed.num_envs == n
    assert [e.core.sim.__class__.__name__ for e in mixed.envs] == ["BatchSimulator", "MujocoBatchSimulator"]
    plain = [RslRlVecEnv(n, seed=21, max_episode_length=T - 2, backend=b) for b in ("ours", "mujoco")]
    rows = [slice(0, n - k), slice(n - k, n)]

    def cat(parts) -> torch.Tensor:
        return torch.cat([p[r] for p, r in zip(parts, rows, strict=True)])

    def same(got, want_parts) -> None:
        for key in ("policy", "critic"):
            want = torch.cat([w[key][r] for w, r in zip(want_parts, rows, strict=True)])
            assert torch.equal(got[key], want), key

    same(mixed.get_observations(), [p.get_observations() for p in plain])
    mixed.episode_length_buf = torch.tensor([0, 1, 2, 3, 4])  # the runner's init_at_random_ep_len
    assert mixed.envs[1].episode_length_buf.tolist() == [3, 4]
    for p in plain:
        p.episode_length_buf = torch.tensor([0, 1, 2, 3, 4])
    rng = np.random.default_rng(4)
    ended = 0
    for _ in range(T):
        a = torch.as_tensor(rng.uniform(-0.3, 0.3, (n, 21)), dtype=torch.float32)
        obs, rew, done, extras = mixed.step(a)
        outs = [p.step(a) for p in plain]
        same(obs, [o[0] for o in outs])
        for got, i in ((rew, 1), (done, 2)):
            assert torch.equal(got, cat([o[i] for o in outs]))
        assert torch.equal(extras["time_outs"], cat([o[3]["time_outs"] for o in outs]))
        if done.any():
            ended += int(done.sum())
            fin = [o[3].get("final_obs", o[0]) for o in outs]
            for key in ("policy", "critic"):
                want = torch.cat([f[key][r] for f, r in zip(fin, rows, strict=True)])
                assert torch.equal(extras["final_obs"][key][done], want[done])
        assert extras["log"]["/reward/velocity"].shape == (n,)
    assert ended >= n  # every robot reached its time limit at least once
    assert torch.equal(mixed.episode_length_buf, cat([p.episode_length_buf for p in plain]))
    with pytest.raises(ValueError, match="mujoco_envs must be in"):
        make_mixed(4, 5)
    with pytest.raises(ValueError, match="do not pass backend"):
        make_mixed(4, 1, backend="ours")
    with pytest.raises(ValueError, match=r"envs\[1\]\.max_episode_length"):
        ConcatVecEnv([RslRlVecEnv(1, max_episode_length=5), RslRlVecEnv(1, max_episode_length=6)])
    assert isinstance(make_mixed(2, 0), RslRlVecEnv)  # one simulator: no wrapper


def test_rh1_train_runs_a_mixed_batch(tmp_path) -> None:
    """``mujoco_envs`` in a run's YAML: rsl_rl's runner trains on the mixed batch (random first episode
    lengths, checkpoints, curve)."""
    pytest.importorskip("mujoco")
    run = train({**TINY, "mujoco_envs": 2}, name="mixed", out=tmp_path, progress=False)
    assert [int(r["iteration"]) for r in csv.DictReader(open(run / "curve.csv"))] == [0, 1]
    assert yaml.safe_load(open(run / "config.yaml"))["mujoco_envs"] == 2
    assert (run / "final_model.pt").exists()


def test_sim_groups_give_each_robot_the_numbers_of_a_plain_batch_with_its_settings(tmp_path) -> None:
    """make_groups: robots 0-1 on a soft, slippery floor, robot 2 at a 0.5 ms time step with stiffer joint
    stops. Against plain batches of 3 built with each group's settings (same seed, same actions): each robot
    has, bit for bit, the observations, rewards and dones of the same robot there; the settings reach the
    simulators, and the defaults stay where a group does not change them."""
    groups = [
        {"robots": 2, "sim": {"floor": {"stiffness": 5.0e4, "friction": 0.5}}},
        {"robots": 1, "sim": {"simulation": {"dt": 5.0e-4, "limit_frequency": 200.0}}},
    ]
    env = make_groups(groups, seed=8, max_episode_length=30)
    assert isinstance(env, ConcatVecEnv) and env.num_envs == 3
    soft, fine = (e.core.sim for e in env.envs)
    assert (soft.floor.stiffness, soft.floor.friction, soft.floor.damping, soft.dt) == (5.0e4, 0.5, 100.0, 1e-3)
    assert (fine.floor.stiffness, fine.dt, fine.config.limit_frequency) == (1.0e5, 5e-4, 200.0)
    assert env.envs[1].core.n_sub == 40  # 20 ms of control at 0.5 ms
    plain = [RslRlVecEnv(3, seed=8, max_episode_length=30, sim_config=group_sim_config(None, g["sim"])) for g in groups]
    rows = [slice(0, 2), slice(2, 3)]

    def cat(parts) -> torch.Tensor:
        return torch.cat([p[r] for p, r in zip(parts, rows, strict=True)])

    assert torch.equal(env.get_observations()["critic"], cat([p.get_observations()["critic"] for p in plain]))
    rng = np.random.default_rng(5)
    for _ in range(8):
        a = torch.as_tensor(rng.uniform(-0.3, 0.3, (3, 21)), dtype=torch.float32)
        obs, rew, done, _ = env.step(a)
        outs = [p.step(a) for p in plain]
        assert torch.equal(obs["critic"], cat([o[0]["critic"] for o in outs]))
        assert torch.equal(rew, cat([o[1] for o in outs])) and torch.equal(done, cat([o[2] for o in outs]))
    assert not torch.equal(outs[0][0]["critic"], outs[1][0]["critic"])  # the settings change the physics
    assert isinstance(make_groups([{"robots": 2}]), RslRlVecEnv)  # one group: no wrapper
    with pytest.raises(ValueError, match=r"groups\[1\]\.sim: floor: unknown field"):
        make_groups([{"robots": 1}, {"robots": 1, "sim": {"floor": {"stifness": 1.0}}}])
    with pytest.raises(ValueError, match=r"groups\[0\]\.robots must be a positive integer"):
        make_groups([{"robots": 0}])
    with pytest.raises(ValueError, match="do not pass backend"):
        make_groups([{"robots": 1}], backend="mujoco")
    # through a run's YAML: rsl_rl's runner trains on the groups, and config.yaml records them
    run = train(
        {**TINY, "sim_groups": [groups[0], {"robots": 2, "sim": groups[1]["sim"]}]},
        name="dr",
        out=tmp_path,
        progress=False,
    )
    assert [int(r["iteration"]) for r in csv.DictReader(open(run / "curve.csv"))] == [0, 1]
    saved = yaml.safe_load(open(run / "config.yaml"))["sim_groups"]
    assert [g["robots"] for g in saved] == [2, 2] and saved[1]["sim"]["simulation"]["dt"] == 5.0e-4


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"n_envz": 4}, "unknown field"),
        ({"sim_groups": [{"robots": 3}]}, r"sim_groups: the groups' robots add up to 3, but the batch has 4"),
        ({"sim_groups": [{"robots": 4, "floor": {}}]}, r"sim_groups\[0\]: unknown field"),
        ({"sim_groups": [{"robots": 4, "backend": "bullet"}]}, r"sim_groups\[0\]\.backend must be"),
        ({"sim_groups": [{"robots": 4, "sim": {"simulation": {"dt": -1.0}}}]}, r"sim_groups\[0\]\.sim: simulation\.dt"),
        ({"sim_groups": [{"robots": 4}], "mujoco_envs": 1}, "sim_groups and mujoco_envs exclude each other"),
        ({"sim_groups": {"robots": 4}}, "sim_groups must be a non-empty list"),
        ({"mujoco_envs": 5}, "mujoco_envs must be an integer in"),
        ({"mujoco_envs": 1, "env": {**TINY["env"], "backend": "mujoco"}}, "exclude each other"),
        ({"n_envs": 0}, "n_envs must be a positive integer"),
        ({"max_minutes": -1}, "max_minutes"),
        ({"env": {"action_mode": "dance"}}, "env: action_mode"),
        ({"runner": {"actor": {"class_name": "MLPModel"}}}, "runner needs"),
        ({"runner": {**TINY["runner"], "epochs": 3}}, "unknown runner field"),
    ],
)
def test_bad_config_names_the_field(change, match) -> None:
    with pytest.raises(ValueError, match=match):
        load_config({**TINY, **change})


def test_a_policy_carries_its_simulator_settings(tmp_path) -> None:
    """A run whose env has a ``sim_config`` (configs/rsl_rl/scratch_fine.yaml: a 0.5 ms step, a stiffer
    tangential spring) plays on those settings: ``policy_env_kwargs`` gives them, the env built from them
    simulates at 0.5 ms, an env on the defaults is refused with the field named, and the same settings
    written out in full are accepted."""
    from agents.policies import make_policy, policy_env_kwargs

    fine = {"simulation": {"dt": 5.0e-4}, "floor": {"tangential_stiffness": 3.0e6, "tangential_damping": 500.0}}
    cfg = {**TINY, "max_iterations": 1, "env": {**TINY["env"], "sim_config": fine}}
    run = train(cfg, name="fine", out=tmp_path, progress=False)
    spec = str(run / "final_model.pt")
    kwargs = policy_env_kwargs(spec)
    assert kwargs["sim_config"] == fine
    env = Rh1WalkV1VectorEnv(2, parallel=False, **kwargs)
    assert env.core.sim.dt == 5.0e-4 and env.core.sim.floor.tangential_stiffness == 3.0e6
    obs, _ = env.reset(seed=[0, 1])
    assert make_policy(spec, env)(obs).shape == (2, 21)
    plain = {k: v for k, v in kwargs.items() if k != "sim_config"}
    with pytest.raises(ValueError, match="sim_config"):
        make_policy(spec, Rh1WalkV1VectorEnv(2, parallel=False, **plain))
    full = {
        "floor": {"stiffness": 1.0e5, "tangential_stiffness": 3.0e6, "tangential_damping": 500.0},
        "simulation": {"dt": 5.0e-4, "integrator": "euler"},
    }
    make_policy(spec, Rh1WalkV1VectorEnv(2, parallel=False, **{**plain, "sim_config": full}))


def test_a_policy_plays_under_other_rewards_but_not_other_actions() -> None:
    """A shipped from-scratch policy trained under its own reward weights: the env it plays in may reward
    differently (evaluation does not read rewards), but a different action scale is refused, named."""
    from pathlib import Path

    from agents.policies import make_policy, policy_env_kwargs

    pretrained = Path(__file__).resolve().parents[1] / "agents" / "pretrained"
    spec = str(pretrained / "rsl_scratch_fine_e3m2_bound_mixed_kl25.pt")
    kwargs = policy_env_kwargs(spec)
    assert "reward_weights" not in kwargs and kwargs["action_mode"] == "pose"
    env = Rh1WalkV1VectorEnv(2, parallel=False, **kwargs)
    obs, _ = env.reset(seed=[0, 1])
    a = make_policy(spec, env)(obs)
    assert a.shape == (2, 21) and np.all(np.isfinite(a))
    bad = Rh1WalkV1VectorEnv(2, parallel=False, **{**kwargs, "residual_scale": 0.25})
    with pytest.raises(ValueError, match="residual_scale"):
        make_policy(spec, bad)
