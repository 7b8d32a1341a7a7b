"""PPO baselines and the evaluation harness: a smoke run that trains, saves, reloads, resumes and
evaluates; determinism of the evaluation; clear errors for a mismatched checkpoint."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from agents.cli import main as cli_main
from agents.evaluate import evaluate, summarize
from agents.policies import make_policy
from agents.train_ppo import learning_curve, load_config, train, vecnormalize_path

TINY = {
    "seed": 3,
    "total_timesteps": 1024,
    "n_envs": 4,
    "env": {"push_impulse": [2.0, 4.0], "push_interval": [1.0, 2.0]},
    "ppo": {"n_steps": 64, "batch_size": 128, "n_epochs": 2, "policy_kwargs": {"net_arch": [16, 16]}},
    "vecnormalize": {"norm_obs": True, "norm_reward": True},
    "eval": {"freq": 512, "episodes": 2, "n_envs": 2},
    "checkpoint_freq": 512,
}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    warnings.filterwarnings("ignore")
    return train(dict(TINY), name="tiny", out=tmp_path_factory.mktemp("runs"), progress=False)


def test_smoke_run_trains_saves_reloads_and_evaluates(run) -> None:
    for f in (
        "config.yaml",
        "best_model.zip",
        "best_model_vecnormalize.pkl",
        "final_model.zip",
        "final_model_vecnormalize.pkl",
        "evaluations.npz",
        "train_time.txt",
    ):
        assert (run / f).exists(), f
    ckpts = sorted((run / "checkpoints").glob("rl_model_*_steps.zip"))
    assert ckpts and vecnormalize_path(ckpts[0]).exists()
    assert load_config(run / "config.yaml")["n_envs"] == 4
    log = np.load(run / "evaluations.npz")  # the EvalCallback's episodes, on a batched env of 2
    assert log["results"].shape[1] == 2 and np.all(log["ep_lengths"] > 0)
    assert learning_curve(run).stat().st_size > 10_000
    res = evaluate({"ppo": str(run / "final_model.zip"), "zero": "zero"}, episodes=1, conditions=("nominal",))
    rows = summarize(res)
    assert [r["controller"] for r in rows] == ["ppo", "zero"] and all(r["episodes"] == 1 for r in rows)
    assert all(np.isfinite(r["return"]) and r["distance_m"] > 0 for r in rows)


def test_resume_continues_from_a_checkpoint(run, tmp_path) -> None:
    from stable_baselines3 import PPO

    again = train(
        dict(TINY, total_timesteps=256), name="again", out=tmp_path, resume=run / "final_model.zip", progress=False
    )
    assert PPO.load(again / "final_model.zip").num_timesteps > PPO.load(run / "final_model.zip").num_timesteps


def test_evaluation_is_deterministic_for_a_seed() -> None:
    a = evaluate({"s": "scripted"}, episodes=2, seed=4, conditions=("pushes", "floor"))
    b = evaluate({"s": "scripted"}, episodes=2, seed=4, conditions=("pushes", "floor"))
    assert [x.__dict__ for x in a] == [y.__dict__ for y in b]
    assert any(x.pushes > 0 for x in a if x.condition == "pushes")


def test_a_checkpoint_for_other_observations_fails_clearly(tmp_path) -> None:
    from stable_baselines3 import PPO

    other = PPO("MlpPolicy", gym.make("Pendulum-v1"), n_steps=64, batch_size=64, device="cpu")
    other.save(tmp_path / "pendulum.zip")
    env = gym.make("Rh1Walk-v0")
    with pytest.raises(ValueError, match=r"expects observations of shape \(3,\).*\(104,\)"):
        make_policy(str(tmp_path / "pendulum.zip"), env)


BAD_CONFIGS = [
    ("n_envs: -3\n", "n_envs"),
    ("learning_rate: 0.1\n", "learning_rate"),
    ("base: oracle\n", "base"),
    ("shift_gain: 0.02\n", "shift_gain needs base: scripted"),  # it feeds the scripted stabiliser
    ("base: scripted\nshift_gain: 0.5\n", "shift_gain must be in"),
    ("eval: {episodes: 0}\n", r"eval\.episodes"),
    ("eval: {seeds: 3}\n", "unknown eval field"),
    ("base: scripted\npolicy_gain: 0\n", "policy_gain 0 needs shift_gain"),  # no output at all
]


@pytest.mark.parametrize(("text", "match"), BAD_CONFIGS)
def test_bad_config_fields_are_named(tmp_path, text, match) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(ValueError, match=match):
        load_config(p)


def test_cli_eval_writes_tables(tmp_path, capsys) -> None:
    assert cli_main(["eval", "--env", "v0", "--episodes", "1", "--conditions", "nominal", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "scripted ZMP" in out and "zero residual" in out
    for f in ("results.csv", "results.json", "episodes.csv"):
        assert (tmp_path / f).stat().st_size > 0


def test_scripted_base_is_added_to_the_policy(tmp_path) -> None:
    from agents.scripted import ScriptedPolicy

    cfg = dict(TINY, total_timesteps=256, base="scripted", eval={"freq": 10_000, "episodes": 1})
    run = train(cfg, name="based", out=tmp_path, progress=False)
    env = gym.make("Rh1Walk-v0")
    pol = make_policy(str(run / "final_model.zip"), env)
    assert pol.base is not None
    obs, _ = env.reset(seed=1)
    for _ in range(5):  # let the stabiliser's filter move off zero
        obs, *_ = env.step(pol(obs))
    raw = pol.model.predict(
        np.clip((obs - pol.norm[0]) / pol.norm[1], -pol.norm[2], pol.norm[2]).astype(np.float32), deterministic=True
    )[0]
    ref = ScriptedPolicy(env)
    ref.shift = pol.base.shift.copy()
    np.testing.assert_allclose(pol(obs), np.clip(raw + ref(obs), -1, 1), atol=1e-6)


def test_the_shipped_checkpoint_walks_on_the_scripted_base() -> None:
    from agents.evaluate import PRETRAINED

    env = gym.make("Rh1Walk-v0")
    pol = make_policy(str(PRETRAINED), env)
    assert pol.base is not None and pol.gain == pytest.approx(0.1) and pol.norm is not None
    assert pol.shift_gain == pytest.approx(0.03) and pol.model.action_space.shape == (23,)
    a, b = (evaluate({"ppo": str(PRETRAINED)}, episodes=1, conditions=("nominal",))[0] for _ in range(2))
    assert not a.fell and a.steps == b.steps and a.ret == b.ret


def test_batched_evaluation_gives_the_single_env_numbers() -> None:
    """Episodes played 3 at a time in the vector env, one at a time, and in a plain Gymnasium loop
    on the single env (return, steps, fall, distance, pushes) agree exactly."""
    from agents.evaluate import PUSHES
    from agents.scripted import ScriptedPolicy

    kw = dict(episodes=3, seed=11, conditions=("pushes",))
    batched = evaluate({"s": "scripted"}, batch=3, **kw)
    single = evaluate({"s": "scripted"}, batch=1, **kw)
    assert [r.__dict__ for r in batched] == [r.__dict__ for r in single]
    env = gym.make("Rh1Walk-v0", **PUSHES)
    pol = ScriptedPolicy(env)
    sim = env.unwrapped.core.sim
    for r in batched:
        obs, _ = env.reset(seed=r.seed)
        pol.reset()
        q0, ret, n = sim.q[0, :2].copy(), 0.0, 0
        while True:
            obs, rew, term, trunc, info = env.step(pol(obs))
            ret, n = ret + rew, n + 1
            if term or trunc:
                break
        assert (r.ret, r.steps, r.fell, r.pushes) == (ret, n, bool(term), int(info["pushes"]))
        assert r.distance == float(np.linalg.norm(sim.q[0, :2] - q0))
    with pytest.raises(ValueError, match="batch"):
        evaluate({"s": "scripted"}, batch=0, **kw)


def test_shift_residual_enters_the_stabiliser_filter() -> None:
    """A pelvis-shift residual r adds α r to the filtered shift (the filter is linear: α = dt × leak)."""
    from agents.scripted import ScriptedPolicy

    env = gym.make("Rh1Walk-v0")
    obs, _ = env.reset(seed=2)
    for _ in range(3):
        obs, *_ = env.step(np.zeros(21))
    a, b = ScriptedPolicy(env), ScriptedPolicy(env)
    r = np.array([0.012, -0.007])
    act_a, act_b = a(obs), b(obs, r)
    alpha = min(1.0, env.unwrapped.dt * a.gains.leak)
    np.testing.assert_allclose(b.shift - a.shift, alpha * r[None], atol=1e-15)
    assert np.abs(act_b - act_a).max() > 1e-3  # the legs move with it
    with pytest.raises(ValueError, match="shift_residual"):
        b(obs, np.zeros(3))


@pytest.mark.parametrize("gain", [0.5, 0.0])
def test_the_pelvis_shift_channel_is_added_to_the_policy(tmp_path, gain) -> None:
    """Joint residuals (gain > 0) and the two pelvis-shift outputs, or the shift outputs alone (gain 0)."""
    from agents.scripted import ScriptedPolicy

    cfg = dict(TINY, total_timesteps=256, base="scripted", policy_gain=gain, shift_gain=0.02,
               eval={"freq": 10_000, "episodes": 1})
    run = train(cfg, name="shifted", out=tmp_path, progress=False)
    env = gym.make("Rh1Walk-v0")
    pol = make_policy(str(run / "final_model.zip"), env)
    n = 23 if gain > 0 else 2
    assert pol.model.action_space.shape == (n,) and pol.shift_gain == pytest.approx(0.02)
    obs, _ = env.reset(seed=1)
    for _ in range(5):
        obs, *_ = env.step(pol(obs))
    z = np.clip((obs - pol.norm[0]) / pol.norm[1], -pol.norm[2], pol.norm[2]).astype(np.float32)
    raw = pol.model.predict(z, deterministic=True)[0]
    ref = ScriptedPolicy(env)
    ref.shift = pol.base.shift.copy()
    want = ref(obs, 0.02 * raw[-2:]) + (gain * raw[:21] if gain > 0 else 0.0)
    np.testing.assert_allclose(pol(obs), np.clip(want, -1, 1), atol=1e-6)
    # the same checkpoint under a run config without the channel: a clear error, not a silent misuse
    other = tmp_path / "other"
    other.mkdir()
    (other / "model.zip").write_bytes((run / "final_model.zip").read_bytes())
    (other / "config.yaml").write_text("base: scripted\n")
    with pytest.raises(ValueError, match=rf"actions of shape \({n},\).*needs \(21,\)"):
        make_policy(str(other / "model.zip"), env)


def test_scripted_gains_spec() -> None:
    from agents.policies import scripted_gains
    from agents.scripted import ScriptedGains, ScriptedPolicy

    g = scripted_gains("k_com=0.4, k_zmp=0.4,leak=8")
    assert g == ScriptedGains(k_com=0.4, k_zmp=0.4, leak=8.0)
    assert scripted_gains("") == ScriptedGains(leak=10.0) == ScriptedPolicy(gym.make("Rh1Walk-v0")).gains
    assert scripted_gains("stabilizer=false").stabilizer is False
    for bad, field in (("k_cog=1", "k_cog"), ("leak=fast", "leak"), ("k_com=-1", "k_com"), ("k_zmp", "k_zmp")):
        with pytest.raises(ValueError, match=field):
            scripted_gains(bad)
    env = gym.make("Rh1Walk-v0")
    pol = make_policy("scripted:k_com=0.4,k_zmp=0.4,leak=8", env)
    assert pol.gains == g


def test_checkpoint_labels_are_short_and_unique() -> None:
    from pathlib import Path

    from agents.evaluate import PRETRAINED, ppo_label

    taken: dict = {}
    for f in (
        "runs/residual/checkpoints/rl_model_499968_steps.zip",
        "runs/residual/checkpoints/rl_model_999936_steps.zip",
        "runs/a_very_long_run_name_indeed/best_model.zip",
        "runs/a_very_long_run_name_indeed/best_model_2.zip",
    ):
        taken[ppo_label(Path(f), taken)] = f
    want = ["PPO residual 0.50M", "PPO residual 1.00M", "PPO a_very_long_run_na", "PPO a_very_long_run_#2"]
    assert list(taken) == want
    assert ppo_label(PRETRAINED) == "PPO pretrained"
