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


def _constant_network(path, bias: np.ndarray) -> None:
    """Make the saved SB3 model's deterministic action the constant ``bias`` whatever the observation: its action
    head's weights zeroed, its bias set (the mean of SB3's Gaussian is that linear head's output)."""
    import torch
    from stable_baselines3 import PPO

    model = PPO.load(path, device="cpu")
    with torch.no_grad():
        model.policy.action_net.weight.zero_()
        model.policy.action_net.bias.copy_(torch.as_tensor(bias))
    model.save(path)


def _play_against_reference(path, bias: np.ndarray, gain: float, shift_gain: float, steps: int = 6) -> None:
    """Play the checkpoint ``path`` (network output ``bias``), loaded by rh1 eval's make_policy, on Rh1Walk-v0
    beside an independent scripted controller fed the same observations: each action must be the documented
    composition clip(scripted(obs, shift_gain × bias[-2:]) + gain × bias[:21], ±1) (configs/ppo/residual.yaml,
    train_ppo.residual_action), and the network must see the observation normalised by SB3's own
    VecNormalize.normalize_obs with the run's saved statistics."""
    import pickle

    from agents.scripted import ScriptedPolicy
    from agents.train_ppo import vecnormalize_path

    env = gym.make("Rh1Walk-v0")
    pol = make_policy(str(path), env)
    assert pol.model.action_space.shape == ((21 if gain > 0 else 0) + (2 if shift_gain > 0 else 0),)
    assert (pol.gain, pol.shift_gain) == (gain, shift_gain)
    ref = ScriptedPolicy(env)  # a second controller: its filter state is its own, from the same observations
    with open(vecnormalize_path(path), "rb") as fh:
        vn = pickle.load(fh)
    seen, predict = [], pol.model.predict

    def spy(o, **kw):  # what the network is given
        seen.append(np.array(o))
        return predict(o, **kw)

    pol.model.predict = spy
    b = bias.astype(np.float64)
    obs, _ = env.reset(seed=1)
    pol.reset()
    moved, clipped = 0.0, 0
    for _ in range(steps):
        act = pol(obs)
        base = ref(obs, shift_gain * b[-2:] if shift_gain > 0 else None)
        summed = base + (gain * b[:21] if gain > 0 else 0.0)
        np.testing.assert_allclose(act, np.clip(summed, -1.0, 1.0), rtol=0, atol=1e-12)
        np.testing.assert_array_equal(seen[-1], vn.normalize_obs(obs))
        moved, clipped = max(moved, float(np.abs(ref.shift).max())), clipped + int(np.sum(np.abs(summed) > 1.0))
        obs, *_ = env.step(act)
    assert moved > 1e-4  # the stabiliser's filter left zero: the scripted part was not trivially zero
    assert clipped > 0 or gain < 1.0  # at gain 1 the ±1 residuals push some leg targets past ±1: the clip acts


def test_scripted_base_is_added_to_the_policy(tmp_path) -> None:
    """A run with ``base: scripted`` (policy_gain 1) gives a checkpoint whose action is the scripted controller's
    plus the network's: with the network made a known constant b, each action equals clip(scripted(obs) + b, ±1),
    the scripted action computed by a separate ScriptedPolicy on the same observations (b of ±1 and 0.5: some
    sums pass ±1 and are clipped)."""
    cfg = dict(TINY, total_timesteps=256, base="scripted", eval={"freq": 10_000, "episodes": 1})
    run = train(cfg, name="based", out=tmp_path, progress=False)
    bias = np.tile([1.0, -1.0, 0.5], 7).astype(np.float32)
    _constant_network(run / "final_model.zip", bias)
    _play_against_reference(run / "final_model.zip", bias, 1.0, 0.0)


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
    """Joint residuals (gain > 0) and the two pelvis-shift outputs, or the shift outputs alone (gain 0): with the
    network made a known constant b, each action equals clip(scripted(obs, 0.02 b[-2:]) + gain b[:21], ±1), the
    scripted action (its filter fed the shift residual) computed by a separate ScriptedPolicy on the same
    observations; the same checkpoint under a run config without the channel is refused, naming both widths."""
    cfg = dict(
        TINY,
        total_timesteps=256,
        base="scripted",
        policy_gain=gain,
        shift_gain=0.02,
        eval={"freq": 10_000, "episodes": 1},
    )
    run = train(cfg, name="shifted", out=tmp_path, progress=False)
    n = 23 if gain > 0 else 2
    joints = np.linspace(-0.9, 0.9, 21) if gain > 0 else np.zeros(0)
    bias = np.concatenate([joints, [0.75, -0.5]]).astype(np.float32)
    _constant_network(run / "final_model.zip", bias)
    _play_against_reference(run / "final_model.zip", bias, gain, 0.02)
    env = gym.make("Rh1Walk-v0")
    # the same checkpoint under a run config without the channel: a clear error, not a silent misuse
    other = tmp_path / "other"
    other.mkdir()
    (other / "model.zip").write_bytes((run / "final_model.zip").read_bytes())
    (other / "config.yaml").write_text("base: scripted\n")
    with pytest.raises(ValueError, match=rf"actions of shape \({n},\).*needs \(21,\)"):
        make_policy(str(other / "model.zip"), env)


def test_the_training_wrapper_steps_the_env_with_the_composed_action() -> None:
    """What PPO trains on: the scripted-base wrapper (train_ppo.scripted_base_wrapper) around the native batched env
    steps it with the documented composition. Beside it a plain env of the same seed is stepped with
    clip(scripted(obs, 0.02 a[:, -2:]) + 0.5 a[:, :21], ±1), the scripted part from a separate ScriptedPolicy on the
    plain env's observations; both give the same observations bit for bit."""
    from agents.scripted import ScriptedPolicy
    from agents.train_ppo import scripted_base_wrapper
    from rh1_env.vector_env import SB3VecEnv

    wrapped = scripted_base_wrapper(0.5, 0.02)(SB3VecEnv(2, parallel=False))
    plain = SB3VecEnv(2, parallel=False)
    wrapped.seed(7)
    plain.seed(7)
    assert wrapped.action_space.shape == (23,)
    obs_w, obs_p = wrapped.reset(), plain.reset()
    ref = ScriptedPolicy(gym.make("Rh1Walk-v0"))
    rng = np.random.default_rng(0)
    for _ in range(5):
        a = rng.uniform(-1.0, 1.0, (2, 23))
        want = np.clip(ref(obs_p, 0.02 * a[:, -2:]) + 0.5 * a[:, :21], -1.0, 1.0)
        np.testing.assert_array_equal(obs_w, obs_p)
        obs_w, obs_p = wrapped.step(a)[0], plain.step(want)[0]
    np.testing.assert_array_equal(obs_w, obs_p)
    assert np.abs(ref.shift).max() > 1e-4  # the shift channel moved the stabiliser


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
