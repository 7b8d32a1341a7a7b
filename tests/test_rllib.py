"""The Ray RLlib path: a local Ray cluster with two env runners trains PPO on Rh1Walk-v1 for two
iterations, writes a checkpoint, resumes from it, and the checkpoint acts as a policy for evaluation;
one env runner with the same seed repeats a run bit for bit; bad configs name their field."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from agents.train_rllib import batch_size, load_config

TINY = {
    "seed": 5,
    "num_env_runners": 2,
    "envs_per_runner": 4,
    "rollout_fragment_length": 8,
    "max_iterations": 2,
    "checkpoint_interval": 1,
    "torch_threads": 1,
    "max_episode_length": 40,
    "env": {"action_mode": "pose", "feedforward": False, "residual_scale": 0.5, "reference_init": [0.0, 2.0]},
    "ppo": {"num_epochs": 1, "num_minibatches": 2},
    "model": {"fcnet_hiddens": [16]},
}


def test_config_defaults_and_batch() -> None:
    cfg = load_config(TINY)
    assert batch_size(cfg) == 2 * 4 * 8
    assert cfg["ppo"]["gamma"] == 0.99 and cfg["model"]["fcnet_activation"] == "elu"
    assert batch_size(load_config(None)) == 64 * 32  # the shipped config: rsl_rl scratch.yaml's batch


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"num_env_runner": 2}, "num_env_runner"),
        ({"envs_per_runner": 0}, "envs_per_runner"),
        ({"ppo": {"learning_rate": 1e-3}}, "learning_rate"),
        ({"ppo": {"lr": -1.0}}, "ppo.lr"),
        ({"model": {"hidden": [8]}}, "hidden"),
        ({"env": {"action_mod": "pose"}}, "action_mod"),
        ({"ppo": {"num_minibatches": 3}}, "num_minibatches"),
        ({"max_minutes": 0}, "max_minutes"),
        ({"sampler": "fast"}, "sampler"),
    ],
)
def test_bad_config_names_the_field(change: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        load_config({**TINY, **change})


def test_folder_that_is_not_a_checkpoint(tmp_path) -> None:
    from agents.policies import make_policy
    from rh1_env.command_env import Rh1WalkV1VectorEnv

    with pytest.raises(SystemExit, match="not an RLlib checkpoint"):
        make_policy(str(tmp_path), Rh1WalkV1VectorEnv(1))


@pytest.fixture(scope="module")
def ray_cluster():
    ray = pytest.importorskip("ray", reason='Ray RLlib is not installed (pip install -e ".[ray]")')
    from agents.train_rllib import init_ray

    init_ray(None, num_cpus=4)
    yield ray
    ray.shutdown()


def test_two_runners_train_checkpoint_resume_and_act(ray_cluster, tmp_path) -> None:
    from agents.policies import make_policy, policy_env_kwargs
    from agents.train_rllib import train
    from rh1_env.command_env import Rh1WalkV1VectorEnv

    run = train(TINY, name="tiny", out=tmp_path, progress=False)
    rows = list(csv.DictReader(open(run / "curve.csv")))
    assert [int(r["iteration"]) for r in rows] == [1, 2]
    assert int(rows[-1]["env_steps"]) >= 2 * batch_size(load_config(TINY))
    assert all(np.isfinite(float(r["mean_return"])) for r in rows if r["mean_return"] != "")
    assert any((run / "tb").iterdir())
    ckpt = run / "checkpoint"
    assert (ckpt / "rllib_checkpoint.json").exists()

    # resume: the counters go on from the checkpoint
    train(TINY, name="tiny", out=tmp_path, iterations=1, resume=ckpt, progress=False)
    rows = list(csv.DictReader(open(run / "curve.csv")))
    assert [int(r["iteration"]) for r in rows] == [1, 2, 3]
    assert int(rows[-1]["env_steps"]) > int(rows[1]["env_steps"])

    # the checkpoint as a policy for rh1 eval / rh1 view, in the run's env settings
    kwargs = policy_env_kwargs(str(ckpt))
    assert kwargs["action_mode"] == "pose" and kwargs["feedforward"] is False
    env = Rh1WalkV1VectorEnv(3, **kwargs)
    policy = make_policy(str(ckpt), env)
    obs, _ = env.reset(seed=0)
    a = policy(obs)
    assert a.shape == (3, 21) and np.all(np.isfinite(a)) and np.all(np.abs(a) <= 1.0)
    assert np.array_equal(policy(obs), a)  # deterministic
    assert policy(obs[0]).shape == (21,)
    obs, reward, *_ = env.step(a)
    assert np.all(np.isfinite(reward))
    with pytest.raises(ValueError, match="action_mode"):
        make_policy(str(ckpt), Rh1WalkV1VectorEnv(1, action_mode="residual"))


def test_one_runner_same_seed_repeats(ray_cluster) -> None:
    from agents.train_rllib import build_config, metrics

    cfg = load_config({**TINY, "num_env_runners": 1})
    results = []
    for _ in range(2):
        algo = build_config(cfg).build_algo()
        try:
            m = metrics(algo.train())
        finally:
            algo.stop()
        results.append(m)
    for key in ("policy_loss", "vf_loss", "entropy"):
        assert np.isfinite(results[0][key]) and results[0][key] == results[1][key], key


def test_native_sampler_gives_rllibs_episodes(ray_cluster) -> None:
    """The array sampler (agents.rllib_runner.NativeEnvRunner) against RLlib's own SingleAgentEnvRunner,
    the same module and seed, deterministic actions: the same observations, actions, rewards and episode
    ends, chunk by chunk, across a fragment boundary and a time limit in mid-fragment (robots reset there:
    the stock runner's reset step is not a sample, so both give 8 steps per robot per fragment)."""
    from ray.rllib.core.columns import Columns
    from ray.rllib.env.single_agent_env_runner import SingleAgentEnvRunner

    from agents.rllib_runner import NativeEnvRunner
    from agents.train_rllib import build_config

    cfg = load_config({**TINY, "num_env_runners": 0, "max_episode_length": 12})
    native = NativeEnvRunner(config=build_config(cfg))
    stock = SingleAgentEnvRunner(config=build_config({**cfg, "sampler": "rllib"}))
    stock.module.set_state(native.module.get_state())
    ids: set[str] = set()  # RLlib episode ids of the chunks left ongoing by the last fragment
    for fragment in range(2):
        ours, theirs = native.sample(explore=False), stock.sample(explore=False)
        assert sum(len(e) for e in ours) == sum(len(e) for e in theirs) == 4 * 8
        key = lambda e: (e.t_started, e.get_observations(0).tobytes())  # noqa: E731
        ours, theirs = sorted(ours, key=key), sorted(theirs, key=key)
        assert len(ours) == len(theirs) == (4 if fragment == 0 else 8)
        for a, b in zip(ours, theirs, strict=True):
            assert a.t_started == b.t_started and len(a) == len(b)
            assert a.is_terminated == b.is_terminated and a.is_truncated == b.is_truncated
            assert np.array_equal(a.get_observations(), b.get_observations())
            assert np.array_equal(a.get_actions(), b.get_actions())
            assert np.allclose(a.get_rewards(), b.get_rewards(), rtol=1e-6, atol=1e-6)
            for k in (Columns.ACTION_DIST_INPUTS, Columns.ACTION_LOGP):
                assert np.array_equal(a.get_extra_model_outputs(k), b.get_extra_model_outputs(k)), k
        if fragment == 1:  # every robot hit the 12-step limit at step 4 of this fragment
            assert sum(e.is_truncated for e in ours) == 4 and not any(e.is_terminated for e in ours)
        continued = {e.id_ for e in ours if e.t_started > 0}
        assert continued == ids  # an ongoing episode keeps its RLlib id across fragments
        ids = {e.id_ for e in ours if not e.is_done}
    native.stop()
    stock.stop()
