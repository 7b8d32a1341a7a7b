"""The rsl_rl path: the VecEnv adapter over the native Rh1Walk-v1 against the vector env itself, a few
iterations of OnPolicyRunner, checkpoints, resume, the policy loaded for evaluation, bad configs."""

from __future__ import annotations

import csv

import numpy as np
import pytest
import torch
import yaml

pytest.importorskip("rsl_rl")

from agents.train_rsl import RslRlPolicy, load_config, train
from rh1_env.command_env import Rh1WalkV1VectorEnv
from rh1_env.rsl_rl_env import PRIVILEGED_SIZE, RslRlVecEnv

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
    pol = RslRlPolicy(run / "final_model.pt")
    a = pol(np.zeros((5, 105)))
    assert a.shape == (5, 21) and np.all(np.isfinite(a))
    np.testing.assert_allclose(pol(np.zeros(105)), a[0], atol=1e-5)  # one row vs a batch: float32 products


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


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"n_envz": 4}, "unknown field"),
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


def test_a_policy_plays_under_other_rewards_but_not_other_actions() -> None:
    """The shipped 2-hour policy trained under its own reward weights: the env it plays in may reward
    differently (evaluation does not read rewards), but a different action scale is refused, named."""
    from pathlib import Path

    from agents.policies import make_policy, policy_env_kwargs

    spec = str(Path(__file__).resolve().parents[1] / "agents" / "pretrained" / "rsl_scratch_2h.pt")
    kwargs = policy_env_kwargs(spec)
    assert "reward_weights" not in kwargs and kwargs["action_mode"] == "pose"
    env = Rh1WalkV1VectorEnv(2, parallel=False, **kwargs)
    obs, _ = env.reset(seed=[0, 1])
    a = make_policy(spec, env)(obs)
    assert a.shape == (2, 21) and np.all(np.isfinite(a))
    bad = Rh1WalkV1VectorEnv(2, parallel=False, **{**kwargs, "residual_scale": 0.25})
    with pytest.raises(ValueError, match="residual_scale"):
        make_policy(spec, bad)
