"""PPO baselines on Rh1Walk-v0 with stable-baselines3, on the native batched vector env.

    rh1 train [--config configs/ppo/residual.yaml] [--name NAME] [--timesteps N] [--seed S] [--resume CKPT]

Everything goes to ``runs/<name>/``: the config as used (``config.yaml``), ``best_model.zip``
(EvalCallback) and ``final_model.zip``, each with its ``VecNormalize`` statistics beside it
(``<model>_vecnormalize.pkl``), periodic checkpoints in ``checkpoints/``, the evaluation log
``evaluations.npz`` and TensorBoard logs in ``tb/`` (when tensorboard is installed).
``--resume`` continues from a checkpoint and its statistics.
"""

from __future__ import annotations

import argparse
import copy
import importlib.util
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents import run_config

REPO = Path(__file__).resolve().parents[1]
DEFAULT_CONFIG = REPO / "configs" / "ppo" / "residual.yaml"
KEYS = {
    "seed",
    "total_timesteps",
    "n_envs",
    "base",
    "policy_gain",
    "shift_gain",
    "env",
    "ppo",
    "vecnormalize",
    "eval",
    "checkpoint_freq",
}
BASES = ("none", "scripted")


def load_config(path: str | Path | dict | None = None) -> dict:
    """A PPO run's YAML (``configs/ppo/*.yaml``) or the same as a dict, checked, with the defaults
    filled in; errors name the field."""
    if isinstance(path, dict):
        cfg, path = copy.deepcopy(path), "config"
    else:
        path = DEFAULT_CONFIG if path is None else Path(path)
        with open(path) as fh:
            cfg = yaml.safe_load(fh)
    if not isinstance(cfg, dict):
        raise ValueError(f"{path}: a PPO config must be a mapping")
    unknown = set(cfg) - KEYS
    if unknown:
        raise ValueError(f"{path}: unknown field(s) {sorted(unknown)}; known: {sorted(KEYS)}")
    for key in ("seed", "total_timesteps", "n_envs", "checkpoint_freq"):
        if key in cfg and (isinstance(cfg[key], bool) or not isinstance(cfg[key], int) or cfg[key] < 0):
            raise ValueError(f"{path}: {key} must be a non-negative integer, got {cfg[key]!r}")
    for key in ("env", "ppo", "vecnormalize", "eval"):
        if not isinstance(cfg.get(key, {}), dict):
            raise ValueError(f"{path}: {key} must be a mapping")
    g = cfg.get("policy_gain", 1.0)
    if isinstance(g, bool) or not isinstance(g, (int, float)) or not 0.0 <= g <= 1.0:
        raise ValueError(f"{path}: policy_gain must be in [0, 1], got {g!r}")
    if cfg.get("base", "none") not in BASES:
        raise ValueError(f"{path}: base must be one of {BASES}, got {cfg['base']!r}")
    sg = cfg.get("shift_gain", 0.0)
    if isinstance(sg, bool) or not isinstance(sg, (int, float)) or not 0.0 <= sg <= 0.2:
        raise ValueError(f"{path}: shift_gain must be in [0, 0.2] m, got {sg!r}")
    if sg > 0 and cfg.get("base", "none") != "scripted":
        raise ValueError(f"{path}: shift_gain needs base: scripted (it feeds the scripted stabiliser)")
    if g == 0 and sg == 0:
        raise ValueError(f"{path}: policy_gain 0 needs shift_gain > 0 (else the policy has no output)")
    out = {
        "seed": 0,
        "total_timesteps": 1_000_000,
        "n_envs": 64,
        "base": "none",
        "policy_gain": 1.0,
        "shift_gain": 0.0,
        "env": {},
        "ppo": {},
        "vecnormalize": {},
        "checkpoint_freq": 500_000,
        **cfg,
    }
    ev = {"freq": 100_000, "episodes": 5, "n_envs": 1}
    unknown = set(cfg.get("eval", {})) - set(ev)
    if unknown:
        raise ValueError(f"{path}: unknown eval field(s) {sorted(unknown)}; known: {sorted(ev)}")
    ev.update(cfg.get("eval", {}))
    for key, val in ev.items():
        if isinstance(val, bool) or not isinstance(val, int) or val < 1:
            raise ValueError(f"{path}: eval.{key} must be a positive integer, got {val!r}")
    out["eval"] = ev
    run_config.check_env(out["env"], path)
    return out


def policy_outputs(nj: int, gain: float, shift_gain: float) -> int:
    """How many outputs a residual policy on the scripted controller has: ``nj`` joint residuals if
    ``gain`` > 0, then two pelvis-shift residuals if ``shift_gain`` > 0."""
    return (nj if gain > 0 else 0) + (2 if shift_gain > 0 else 0)


def residual_action(base, actions, obs, gain: float = 1.0, shift_gain: float = 0.0):
    """The env action of a residual policy on the scripted controller: ``gain`` × the policy's joint
    residuals + the scripted action (:class:`ScriptedPolicy` ``base`` on the raw observations),
    clipped to ±1. With ``shift_gain`` > 0 the policy's last two outputs × ``shift_gain`` (m) are
    added to the stabiliser's pelvis-shift target (a task-space residual); with ``gain`` 0 those
    are its only outputs (:func:`policy_outputs`)."""
    a = np.asarray(actions, dtype=float)
    shift = shift_gain * a[..., -2:] if shift_gain > 0 else None
    act = base(obs, shift)
    if gain > 0:
        act = act + gain * a[..., : base.model.njoints]
    return np.clip(act, -1.0, 1.0)


def scripted_base_wrapper(gain: float = 1.0, shift_gain: float = 0.0):
    """A ``VecEnvWrapper`` that adds the scripted controller's action (:class:`ScriptedPolicy`, on the
    raw observations) to ``gain`` × the agent's: residual policy learning on the ZMP stabiliser
    (:func:`residual_action`; ``shift_gain`` > 0 adds the two pelvis-shift outputs, and its action
    space has :func:`policy_outputs` dimensions)."""
    from gymnasium import spaces
    from stable_baselines3.common.vec_env import VecEnvWrapper

    from agents.scripted import ScriptedPolicy

    class ScriptedBase(VecEnvWrapper):
        def __init__(self, venv) -> None:
            n = policy_outputs(venv.action_space.shape[0], gain, shift_gain)
            super().__init__(venv, action_space=spaces.Box(-1.0, 1.0, (n,), dtype=np.float32))
            self.base = ScriptedPolicy(venv.venv)
            self._obs = None

        def reset(self):
            self._obs = self.venv.reset()
            self.base.reset()
            return self._obs

        def step_async(self, actions) -> None:
            self.venv.step_async(residual_action(self.base, actions, self._obs, gain, shift_gain))

        def step_wait(self):
            obs, reward, done, infos = self.venv.step_wait()
            if np.any(done):
                self.base.reset(np.flatnonzero(done))
            self._obs = obs
            return obs, reward, done, infos

    return ScriptedBase


def make_vec_env(cfg: dict, n_envs: int, seed: int, training: bool = True):
    """The native batched env (SB3 adapter), the scripted base if asked, episode statistics and
    ``VecNormalize``."""
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from rh1_env.vector_env import SB3VecEnv

    venv = SB3VecEnv(n_envs, parallel=n_envs > 1, **run_config.env_kwargs(cfg["env"]))
    venv.seed(seed)
    if cfg.get("base", "none") == "scripted":
        venv = scripted_base_wrapper(float(cfg.get("policy_gain", 1.0)), float(cfg.get("shift_gain", 0.0)))(venv)
    venv = VecMonitor(venv)
    vn = dict(cfg["vecnormalize"])
    if not training:
        vn.update(training=False, norm_reward=False)
    return VecNormalize(venv, **vn)


def run_config_for(model_path: str | Path) -> dict | None:
    """The run config of a saved model: ``<stem>.yaml`` beside it, else ``config.yaml`` in its folder
    or the folder above (checkpoints/); None if there is none."""
    p = Path(model_path)
    for c in (p.with_suffix(".yaml"), p.parent / "config.yaml", p.parent.parent / "config.yaml"):
        if c.exists():
            return load_config(c)
    return None


def vecnormalize_path(model_path: str | Path) -> Path:
    """Where a model's ``VecNormalize`` statistics live: ``<stem>_vecnormalize.pkl`` beside it (SB3's
    checkpoints: ``rl_model_vecnormalize_<n>_steps.pkl``)."""
    p = Path(model_path)
    if p.name.startswith("rl_model_"):
        return p.with_name(p.name.replace("rl_model_", "rl_model_vecnormalize_").replace(".zip", ".pkl"))
    return p.with_name(p.stem + "_vecnormalize.pkl")


def train(
    config: str | Path | dict | None = None,
    name: str | None = None,
    out: str | Path = "runs",
    timesteps: int | None = None,
    seed: int | None = None,
    resume: str | Path | None = None,
    progress: bool = True,
    verbose: int = 0,
) -> Path:
    """Train (or resume) one PPO run; returns its folder."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback, CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecNormalize

    cfg = load_config(config)
    if timesteps is not None:
        cfg["total_timesteps"] = int(timesteps)
    if seed is not None:
        cfg["seed"] = int(seed)
    name = name or (Path(config).stem if isinstance(config, (str, Path)) else "ppo")
    run = Path(out) / name
    run.mkdir(parents=True, exist_ok=True)
    with open(run / "config.yaml", "w") as fh:
        yaml.safe_dump(cfg, fh, sort_keys=False)
    n, s = int(cfg["n_envs"]), int(cfg["seed"])
    venv = make_vec_env(cfg, n, s)
    eval_env = make_vec_env(cfg, int(cfg["eval"]["n_envs"]), s + 10_000, training=False)
    tb = str(run / "tb") if importlib.util.find_spec("tensorboard") else None
    if resume is not None:
        stats = vecnormalize_path(resume)
        if not stats.exists():
            raise FileNotFoundError(f"--resume: no VecNormalize statistics {stats} beside {resume}")
        venv = VecNormalize.load(str(stats), venv.venv)
        model = PPO.load(resume, env=venv, device="cpu", tensorboard_log=tb)
        if model.observation_space.shape != venv.observation_space.shape:
            raise ValueError(
                f"--resume: {resume} expects observations {model.observation_space.shape}, "
                f"the env gives {venv.observation_space.shape}"
            )
    else:
        model = PPO("MlpPolicy", venv, seed=s, device="cpu", tensorboard_log=tb, verbose=verbose, **cfg["ppo"])

    class SaveStats(BaseCallback):
        """Saves the training env's VecNormalize statistics beside each new best model."""

        def _on_step(self) -> bool:
            venv.save(str(run / "best_model_vecnormalize.pkl"))
            return True

    ev = cfg["eval"]
    callbacks = CallbackList(
        [
            EvalCallback(
                eval_env,
                best_model_save_path=str(run),
                log_path=str(run),
                n_eval_episodes=int(ev["episodes"]),
                eval_freq=max(int(ev["freq"]) // n, 1),
                deterministic=True,
                callback_on_new_best=SaveStats(),
                verbose=verbose,
            ),
            CheckpointCallback(
                save_freq=max(int(cfg["checkpoint_freq"]) // n, 1),
                save_path=str(run / "checkpoints"),
                save_vecnormalize=True,
            ),
        ]
    )
    bar = progress and importlib.util.find_spec("tqdm") is not None and importlib.util.find_spec("rich") is not None
    t0 = time.perf_counter()
    model.learn(int(cfg["total_timesteps"]), callback=callbacks, progress_bar=bar, reset_num_timesteps=resume is None)
    wall = time.perf_counter() - t0
    model.save(run / "final_model.zip")
    venv.save(str(run / "final_model_vecnormalize.pkl"))
    with open(run / "train_time.txt", "w") as fh:
        fh.write(f"{wall:.1f} s for {model.num_timesteps} steps ({model.num_timesteps / wall:.0f} steps/s)\n")
    venv.close()
    eval_env.close()
    return run


def learning_curve(run: str | Path, out: str | Path | None = None) -> Path:
    """PNG of the EvalCallback log (``evaluations.npz``) against env steps: the mean return with its
    standard error, and the share of episodes that ended before the log's longest one (the falls,
    when every reference gait has the same length, as with the default ``gait.n_steps``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    run = Path(run)
    log = np.load(run / "evaluations.npz")
    steps, res, lengths = log["timesteps"], log["results"], log["ep_lengths"]
    n = res.shape[1]
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    m, se = res.mean(axis=1), res.std(axis=1) / np.sqrt(n)
    ax.plot(steps, m, color="tab:blue", label=f"PPO (deterministic), mean of {n} evaluation episodes")
    ax.fill_between(steps, m - se, m + se, color="tab:blue", alpha=0.2, label="± standard error")
    ax.set_ylabel("episode return")
    ax.set_title(f"Learning curve: {run.name}")
    ax.legend(fontsize=8)
    short = 100.0 * (lengths < lengths.max()).mean(axis=1)
    ax2.plot(steps, short, color="tab:red", marker="o", ms=3)
    ax2.set_ylabel("episodes cut short %")
    ax2.set_xlabel("environment steps")
    ax2.set_ylim(bottom=0)
    fig.tight_layout()
    out = run / "learning_curve.png" if out is None else Path(out)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--config", type=Path, default=DEFAULT_CONFIG, help="PPO YAML (default configs/ppo/residual.yaml)")
    ap.add_argument("--name", default=None, help="run name: runs/<name>/ (default: the config's name)")
    ap.add_argument("--out", type=Path, default=Path("runs"), help="parent folder of runs (default runs)")
    ap.add_argument("--timesteps", type=int, default=None, help="override total_timesteps")
    ap.add_argument("--seed", type=int, default=None, help="override seed")
    ap.add_argument("--resume", type=Path, default=None, help="continue from this checkpoint (.zip)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")


def run_from_args(args: argparse.Namespace) -> int:
    run = train(args.config, args.name, args.out, args.timesteps, args.seed, args.resume, not args.no_progress)
    print(f"run: {run}  ({(run / 'train_time.txt').read_text().strip()})")
    if (run / "evaluations.npz").exists():
        print(f"learning curve: {learning_curve(run)}")
    print(f"evaluate it:  rh1 eval --ppo {run / 'best_model.zip'}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m agents.train_ppo`` is ``rh1 train --trainer sb3``."""
    ap = argparse.ArgumentParser(prog="python -m agents.train_ppo", description=__doc__.strip().splitlines()[0])
    add_arguments(ap)
    return run_from_args(ap.parse_args(argv))


if __name__ == "__main__":
    raise SystemExit(main())


__all__: list[Any] = ["learning_curve", "load_config", "make_vec_env", "train", "vecnormalize_path"]
