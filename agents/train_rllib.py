"""PPO on Rh1Walk-v1 with Ray RLlib (new API stack), on one machine or a Ray cluster.

    rh1 train --engine rllib --config configs/rllib/ppo.yaml [--num-env-runners K] [--address auto]
              [--name N] [--iterations I] [--seed S] [--resume runs/rllib_ppo/checkpoint]

Each env runner (a Ray actor) steps one native batched env, :class:`rh1_env.command_env.Rh1WalkV1VectorEnv`:
``envs_per_runner`` robots in one compiled call, made by :func:`make_vector_env` through Gymnasium's vector
entry point (``gym_env_vectorize_mode="vector_entry_point"``). That callable is registered in Ray's own,
cluster-wide env registry (``ray.tune.register_env``, as ``ENV_NAME``), not by a Gymnasium name: Gymnasium
1.x has no plugin registration, so a name such as ``"Rh1Walk-v1"`` is unknown inside a fresh env runner
(``NameNotFound``, which RLlib reports as an ``IndexError``). The config has no env name to get wrong; each
env runner unpickles the creator by reference and imports ``rh1_env`` where it runs.

Where RLlib's time goes per env step, and the defaults that amortise it (``docs/scaling.md`` has what the
profiles showed): the physics is one compiled call for all robots of a runner, but RLlib's own env runner
(``SingleAgentEnvRunner``) then handles every robot in Python: the episode bookkeeping
(``SingleAgentEpisode.add_env_step``), the env-to-module and module-to-env connectors and Gymnasium's
``DictInfoToList``, which turns the env's info dict of arrays into one dict per robot. So

- the env runners are :class:`agents.rllib_runner.NativeEnvRunner` (``sampler: native``, the default;
  ``sampler: rllib`` is RLlib's runner): RLlib's runner with an array sampler, one batched forward pass and
  one env call per control step, the episode chunks built from arrays at the end of the fragment, robots
  reset in the step that ends their episode (``autoreset_mode="SameStep"``);
- the env's info is dropped (:class:`LeanInfo`): Rh1Walk-v1 reports 20 per-robot terms per step, none of
  which PPO reads; falls are counted from ``terminated`` instead;
- many robots per runner (64): the module's forward pass and the env call are per runner, not per robot;
- a long rollout fragment (32 steps per robot), so the per-``sample()`` costs (weight sync, episode cuts,
  metrics) are spread over 2048 steps;
- no action unsquash/clip connector pass (``normalize_actions=False, clip_actions=False``): the env clips
  the actions to [−1, 1] in its compiled step, RLlib's pass copies and clips them robot by robot;
- no observation filter connector (``MeanStdFilter`` adds a per-robot pass per step): the policy sees the
  raw observation;
- on one machine, no env runner actor (``num_env_runners: 0``, the default): the driver samples its robots
  between updates, as rsl_rl does, and skips the Ray hand-over of each fragment (``benchmarks/bench_rllib.py``,
  10 rounds: a median 0.82 of rsl_rl's steps/s, against 0.68 with one runner); on a cluster
  ``--num-env-runners K`` adds them.

The YAML (``configs/rllib/ppo.yaml`` documents every field): run fields (``RUN_KEYS``, ``sampler`` among
them), ``env`` (Rh1Walk-v1 keyword arguments, checked by the env's own ``EnvConfig``), ``ppo``
(``PPO_KEYS``: PPOConfig.training fields) and ``model`` (``MODEL_KEYS``: RLlib ``DefaultModelConfig`` fields,
and ``init_std``, the policy's initial action std: :func:`set_initial_std`). A wrong field raises
``ValueError`` naming it, before Ray starts.

Everything goes to ``runs/<name>/`` (default ``rllib_<config name>``): ``config.yaml`` as used,
``checkpoint/`` (RLlib's ``Algorithm.save_to_path``: every ``checkpoint_interval`` iterations and at the end),
TensorBoard scalars in ``tb/`` and ``curve.csv`` (the columns of the rsl_rl runs). ``--resume CHECKPOINT``
restores the algorithm (module, optimiser, connector states, counters) and goes on; ``curve.csv`` goes on.

Reproducibility: ``seed`` seeds torch and numpy on the learner and every env runner (RLlib: ``seed`` +
runner index) and the robots (runner w's robot j resets with ``seed + w·envs_per_runner + j``). With one env
runner (or none), the same seed and the same thread counts, two runs give the same losses bit
for bit on this machine (``tests/test_rllib.py`` checks it). With several env runners RLlib merges their
samples in the order they arrive, so runs are reproducible only up to that order.
"""

from __future__ import annotations

import argparse
import copy
import csv
import os
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents import run_config

REPO = Path(__file__).resolve().parents[1]
DEFAULT_CONFIG = REPO / "configs" / "rllib" / "ppo.yaml"
RUN_KEYS = {
    "seed": 0,
    "num_env_runners": 0,
    "envs_per_runner": 64,
    "rollout_fragment_length": 32,
    "cpus_per_env_runner": 1,
    "num_learners": 0,
    "max_iterations": 1000,
    "max_minutes": None,
    "checkpoint_interval": 50,
    "torch_threads": 2,
    "max_episode_length": 1000,
    "sampler": "native",
}
SAMPLERS = ("native", "rllib")  # agents.rllib_runner.NativeEnvRunner, or RLlib's SingleAgentEnvRunner
PPO_KEYS = {
    "num_epochs": 5,
    "num_minibatches": 4,
    "lr": 1.0e-3,
    "gamma": 0.99,
    "lambda_": 0.95,
    "clip_param": 0.2,
    "vf_loss_coeff": 1.0,
    "vf_clip_param": 10000.0,
    "entropy_coeff": 0.005,
    "grad_clip": 1.0,
    "use_kl_loss": False,
    "kl_coeff": 0.2,
    "kl_target": 0.01,
}
MODEL_KEYS = {"fcnet_hiddens": [256, 128], "fcnet_activation": "elu", "vf_share_layers": False, "init_std": 0.3}
CURVE_FIELDS = ("iteration", "wall_s", "env_steps", "mean_return", "mean_length", "fell", "episodes")
CHECKPOINT = "checkpoint"
ENV_NAME = "rh1_walk_v1_native"  # Ray's env registry (not Gymnasium's): make_vector_env


def load_config(path: str | Path | dict | None = None) -> dict:
    """An RLlib run's YAML (or the same dict), checked, defaults filled in; errors name the field."""
    if isinstance(path, dict):
        cfg, where = copy.deepcopy(path), "config"
    else:
        where = str(DEFAULT_CONFIG if path is None else path)
        with open(where) as fh:
            cfg = yaml.safe_load(fh)
    if not isinstance(cfg, dict):
        raise ValueError(f"{where}: an RLlib config must be a mapping")
    known = set(RUN_KEYS) | {"env", "ppo", "model"}
    unknown = set(cfg) - known
    if unknown:
        raise ValueError(f"{where}: unknown field(s) {sorted(unknown)}; known: {sorted(known)}")
    out: dict[str, Any] = {**copy.deepcopy(RUN_KEYS), **cfg}
    minimum = {"seed": 0, "num_env_runners": 0, "num_learners": 0}
    if out["sampler"] not in SAMPLERS:
        raise ValueError(f"{where}: sampler must be one of {list(SAMPLERS)}, got {out['sampler']!r}")
    for key in RUN_KEYS:
        if key in ("max_minutes", "sampler"):
            continue
        v = out[key]
        lo = minimum.get(key, 1)
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ValueError(f"{where}: {key} must be an integer ≥ {lo}, got {v!r}")
    mm = out["max_minutes"]
    if mm is not None and (isinstance(mm, bool) or not isinstance(mm, (int, float)) or mm <= 0):
        raise ValueError(f"{where}: max_minutes must be a positive number of minutes or null, got {mm!r}")
    for part, defaults in (("ppo", PPO_KEYS), ("model", MODEL_KEYS)):
        given = out.get(part) or {}
        if not isinstance(given, dict):
            raise ValueError(f"{where}: {part} must be a mapping")
        bad = set(given) - set(defaults)
        if bad:
            raise ValueError(f"{where}: unknown {part} field(s) {sorted(bad)}; known: {sorted(defaults)}")
        merged = {**copy.deepcopy(defaults), **given}
        for key, default in defaults.items():
            v = merged[key]
            if key == "init_std":
                ok = not isinstance(v, bool) and isinstance(v, (int, float)) and np.isfinite(v) and v > 0
            elif isinstance(default, bool):
                ok = isinstance(v, bool)
            elif isinstance(default, (int, float)):
                ok = not isinstance(v, bool) and isinstance(v, (int, float)) and np.isfinite(v) and v >= 0
            elif isinstance(default, list):
                ok = isinstance(v, list) and len(v) > 0 and all(isinstance(h, int) and h > 0 for h in v)
            else:
                ok = isinstance(v, str)
            if not ok:
                raise ValueError(f"{where}: {part}.{key} has a bad value {v!r} (default {default!r})")
        out[part] = merged
    for key in ("num_epochs", "num_minibatches"):
        if not isinstance(out["ppo"][key], int) or out["ppo"][key] < 1:
            raise ValueError(f"{where}: ppo.{key} must be an integer ≥ 1, got {out['ppo'][key]!r}")
    if batch_size(out) % out["ppo"]["num_minibatches"]:
        raise ValueError(
            f"{where}: ppo.num_minibatches ({out['ppo']['num_minibatches']}) must divide the samples per update "
            f"({batch_size(out)} = max(1, num_env_runners) × envs_per_runner × rollout_fragment_length)"
        )
    env = out.get("env") or {}
    if not isinstance(env, dict):
        raise ValueError(f"{where}: env must be a mapping")
    out["env"] = dict(env)
    run_config.check_env(out["env"], where)
    return out


def batch_size(cfg: dict) -> int:
    """Samples per PPO update: every env runner's robots × the rollout fragment."""
    return max(1, int(cfg["num_env_runners"])) * int(cfg["envs_per_runner"]) * int(cfg["rollout_fragment_length"])


def _lean_info_class():
    from gymnasium.vector import VectorWrapper

    class LeanInfo(VectorWrapper):
        """The native vector env with an empty info (RLlib turns each info key into a per-robot dict every
        step, and PPO reads none of them) and per-runner robot seeds (module doc)."""

        def __init__(self, env, seed_offset: int) -> None:
            super().__init__(env)
            self.seed_offset = int(seed_offset)

        def reset(self, *, seed=None, options=None):
            if isinstance(seed, int):  # RLlib's runner seed is seed + w; robots get seed + w·N + j
                seed = seed + self.seed_offset
            obs, _ = self.env.reset(seed=seed, options=options)
            return obs, {}

        def step(self, actions):
            obs, rew, term, trunc, info = self.env.step(actions)
            if "final_obs" in info:  # SameStep autoreset (NativeEnvRunner): the ended episodes' last obs
                return obs, rew, term, trunc, {"final_obs": info["final_obs"]}
            return obs, rew, term, trunc, {}

    return LeanInfo


def make_vector_env(env_config: dict) -> Any:
    """RLlib's env creator: an env runner's ``EnvContext`` (the run's ``env`` kwargs plus ``num_envs``,
    ``max_episode_length`` and ``threads``) → the native batched Rh1Walk-v1 of ``num_envs`` robots with an
    empty info (``LeanInfo``); numba and torch use ``threads`` threads in this process."""
    import numba
    import torch

    from rh1_env.command_env import Rh1WalkV1VectorEnv

    cfg = dict(env_config)
    n = int(cfg.pop("num_envs", 1))
    steps = int(cfg.pop("max_episode_length", 1000))
    threads = int(cfg.pop("threads", 1))
    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    torch.set_num_threads(threads)
    worker = int(getattr(env_config, "worker_index", 0) or 0)
    env = Rh1WalkV1VectorEnv(n, max_episode_steps=steps, parallel=n > 1 and threads > 1, **run_config.env_kwargs(cfg))
    env.core.footsteps_in_info = False
    return _lean_info_class()(env, seed_offset=worker * n - worker)


def set_initial_std(module: Any, std: float) -> None:
    """Start the policy's Gaussian at ``std`` everywhere: RLlib's default PPO head outputs (mean, log σ) and
    starts near σ = 1, a full ±1 action of noise. The log-σ rows of its last layer get zero weights and
    the bias log ``std``, as rsl_rl's ``init_std`` (they stay trainable)."""
    import torch

    last = [m for m in module.pi.modules() if isinstance(m, torch.nn.Linear)][-1]
    half = last.out_features // 2
    with torch.no_grad():
        last.weight[half:].zero_()
        last.bias[half:].fill_(float(np.log(std)))


def _callback_class(init_std: float):
    from ray.rllib.callbacks.callbacks import RLlibCallback

    class Rh1Callback(RLlibCallback):
        """The initial action std on every learner and env runner (:func:`set_initial_std`), and per ended
        episode whether it ended early (a fall or a diverging simulation)."""

        def on_algorithm_init(self, *, algorithm, metrics_logger=None, **kwargs) -> None:
            algorithm.learner_group.foreach_learner(lambda lr: set_initial_std(lr.module["default_policy"], init_std))
            algorithm.env_runner_group.foreach_env_runner(
                lambda er: set_initial_std(er.module, init_std), local_env_runner=True
            )

        def on_episode_end(self, *, episode, metrics_logger=None, **kwargs) -> None:
            if metrics_logger is not None:
                metrics_logger.log_value("fell", float(episode.is_terminated), reduce="mean", window=1000)

    return Rh1Callback


def build_config(cfg: dict, num_env_runners: int | None = None):
    """The RLlib ``PPOConfig`` of a checked run config (:func:`load_config`)."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig
    from ray.tune.registry import register_env

    register_env(ENV_NAME, make_vector_env)  # in Ray's cluster-wide registry: every env runner finds it
    cfg = copy.deepcopy(cfg)
    if num_env_runners is not None:
        cfg["num_env_runners"] = int(num_env_runners)
    k = int(cfg["num_env_runners"])
    threads = int(cfg["cpus_per_env_runner"])
    ppo = dict(cfg["ppo"])
    nmb = int(ppo.pop("num_minibatches"))
    env_config = {**cfg["env"], "max_episode_length": int(cfg["max_episode_length"]), "threads": threads}
    runner_cls = None
    if cfg["sampler"] == "native":  # the array sampler: robots reset in the step that ends their episode
        from agents.rllib_runner import NativeEnvRunner

        runner_cls = NativeEnvRunner
        env_config["autoreset_mode"] = "SameStep"
    if k == 0:  # the driver samples: the env may use the learner's threads while the learner waits
        env_config["threads"] = int(cfg["torch_threads"])
    return (
        PPOConfig()
        # the env clips actions to its box itself: RLlib's per-robot unsquash/clip pass would be a second one
        .environment(
            env=ENV_NAME,
            env_config=env_config,
            disable_env_checking=True,
            normalize_actions=False,
            clip_actions=False,
        )
        .env_runners(
            num_env_runners=k,
            num_envs_per_env_runner=int(cfg["envs_per_runner"]),
            gym_env_vectorize_mode="vector_entry_point",
            rollout_fragment_length=int(cfg["rollout_fragment_length"]),
            num_cpus_per_env_runner=threads,
            batch_mode="truncate_episodes",
            env_runner_cls=runner_cls,
        )
        .learners(num_learners=int(cfg["num_learners"]))
        .training(train_batch_size_per_learner=batch_size(cfg), minibatch_size=batch_size(cfg) // nmb, **ppo)
        .rl_module(model_config=DefaultModelConfig(**{k: v for k, v in cfg["model"].items() if k != "init_std"}))
        .callbacks(_callback_class(float(cfg["model"]["init_std"])))
        .reporting(metrics_num_episodes_for_smoothing=100)
        .debugging(seed=int(cfg["seed"]), log_level="ERROR")
    )


def init_ray(address: str | None = None, num_cpus: int | None = None) -> None:
    """Join the Ray cluster at ``address`` (``auto``: the one ``ray start`` made on this machine), or start a
    local one. Workers get this checkout on their ``PYTHONPATH``; on a cluster every node needs the package
    installed (``pip install -e ".[ray]"``) at the same path, or ``ray job submit --working-dir``."""
    import ray

    if ray.is_initialized():
        return
    path = os.pathsep.join(p for p in (str(REPO), os.environ.get("PYTHONPATH", "")) if p)
    runtime_env = {"env_vars": {"PYTHONPATH": path}}
    if address is None:
        ray.init(num_cpus=num_cpus, include_dashboard=False, runtime_env=runtime_env, log_to_driver=False)
    else:
        ray.init(address=address, runtime_env=runtime_env, log_to_driver=False)


def local_cpus(cfg: dict) -> int:
    """Logical CPUs of a local Ray cluster: enough for the runners (each ``cpus_per_env_runner``) and the
    driver; PPO is synchronous, so the learner and the runners take turns on the real cores."""
    need = int(cfg["num_env_runners"]) * int(cfg["cpus_per_env_runner"]) + 1 + int(cfg["num_learners"])
    return max(os.cpu_count() or 1, need)


def _scalar(d: dict, *keys: str) -> float | None:
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    try:
        v = float(d)
    except (TypeError, ValueError):
        return None
    return v if np.isfinite(v) else None


def metrics(result: dict) -> dict:
    """The scalars of one ``Algorithm.train()`` result that we log (``None`` where RLlib has none yet)."""
    learner = result.get("learners", {}).get("default_policy", {})
    return {
        "env_steps": _scalar(result, "env_runners", "num_env_steps_sampled_lifetime")
        or _scalar(result, "num_env_steps_sampled_lifetime"),
        "mean_return": _scalar(result, "env_runners", "episode_return_mean"),
        "mean_length": _scalar(result, "env_runners", "episode_len_mean"),
        "fell": _scalar(result, "env_runners", "fell"),
        "episodes": _scalar(result, "env_runners", "num_episodes"),
        "policy_loss": _scalar(learner, "policy_loss"),
        "vf_loss": _scalar(learner, "vf_loss"),
        "entropy": _scalar(learner, "entropy"),
        "kl": _scalar(learner, "mean_kl_loss"),
        "sample_s": _scalar(result, "env_runners", "sample"),
    }


def train(
    config: str | Path | dict | None = None,
    name: str | None = None,
    out: str | Path = "runs",
    iterations: int | None = None,
    seed: int | None = None,
    resume: str | Path | None = None,
    progress: bool = True,
    num_env_runners: int | None = None,
    address: str | None = None,
) -> Path:
    """Train (or resume) one RLlib PPO run on Rh1Walk-v1; returns its folder (module doc)."""
    import torch
    from torch.utils.tensorboard import SummaryWriter
    from tqdm import tqdm

    cfg = load_config(config)
    if iterations is not None:
        cfg["max_iterations"] = int(iterations)
    if seed is not None:
        cfg["seed"] = int(seed)
    if num_env_runners is not None:
        if num_env_runners < 0:
            raise ValueError(f"--num-env-runners must be ≥ 0, got {num_env_runners}")
        cfg["num_env_runners"] = int(num_env_runners)
        load_config(cfg)  # the minibatches must still divide the new batch
    if resume is not None and not Path(resume).is_dir():
        raise FileNotFoundError(f"--resume: {resume} is not an RLlib checkpoint folder")
    name = name or (f"rllib_{Path(config).stem}" if isinstance(config, (str, Path)) else "rllib")
    run = Path(out) / name
    run.mkdir(parents=True, exist_ok=True)
    with open(run / "config.yaml", "w") as fh:
        yaml.safe_dump(cfg, fh, sort_keys=False)
    torch.set_num_threads(int(cfg["torch_threads"]))
    init_ray(address, local_cpus(cfg) if address is None else None)
    algo = build_config(cfg).build_algo()
    try:
        if resume is not None:
            algo.restore_from_path(str(Path(resume).resolve()))
        curve_path = run / "curve.csv"
        wall0 = 0.0
        if resume is not None and curve_path.exists():
            with open(curve_path) as fh:
                rows = list(csv.DictReader(fh))
            wall0 = float(rows[-1]["wall_s"]) if rows else 0.0
        elif curve_path.exists():
            curve_path.unlink()
        new = not curve_path.exists()
        fh = open(curve_path, "a", newline="")
        w = csv.writer(fh)
        if new:
            w.writerow(CURVE_FIELDS)
        tb = SummaryWriter(str(run / "tb"))
        n_iter = int(cfg["max_iterations"])
        limit = cfg["max_minutes"]
        bar = tqdm(total=n_iter, desc=f"RLlib PPO {name}", unit="it", disable=not progress, dynamic_ncols=True)
        t0 = time.perf_counter()
        steps_here = 0
        first_steps = None
        for i in range(n_iter):
            result = algo.train()
            m = metrics(result)
            it = int(result.get("training_iteration", i + 1))
            wall = wall0 + time.perf_counter() - t0
            steps = int(m["env_steps"] or 0)
            first_steps = steps - batch_size(cfg) if first_steps is None else first_steps
            steps_here = steps - first_steps
            w.writerow(
                [
                    it,
                    round(wall, 2),
                    steps,
                    *("" if m[k] is None else round(m[k], 4) for k in ("mean_return", "mean_length", "fell")),
                    int(m["episodes"] or 0),
                ]
            )
            fh.flush()
            for k, v in m.items():
                if v is not None and k != "env_steps":
                    tb.add_scalar(f"rllib/{k}", v, steps)
            tb.add_scalar("rllib/env_steps_per_s", steps_here / max(time.perf_counter() - t0, 1e-9), steps)
            bar.update(1)
            if m["mean_return"] is not None:
                bar.set_postfix(
                    ret=round(m["mean_return"], 1),
                    len=round(m["mean_length"] or 0.0),
                    fell=None if m["fell"] is None else round(m["fell"], 3),
                    refresh=False,
                )
            if int(cfg["checkpoint_interval"]) and it % int(cfg["checkpoint_interval"]) == 0:
                algo.save_to_path(str((run / CHECKPOINT).resolve()))
            if limit is not None and wall - wall0 >= 60.0 * limit:
                break
        bar.close()
        wall = time.perf_counter() - t0
        algo.save_to_path(str((run / CHECKPOINT).resolve()))
        fh.close()
        tb.close()
        with open(run / "train_time.txt", "w") as tf:
            tf.write(
                f"{wall:.1f} s for {steps_here} steps ({steps_here / wall:.0f} steps/s, with Ray's start-up not "
                f"counted) this time; curve.csv: the whole run\n"
            )
    finally:
        algo.stop()
    return run


def is_checkpoint(path: str | Path) -> bool:
    """Whether ``path`` is an RLlib algorithm checkpoint folder (``Algorithm.save_to_path``)."""
    p = Path(path)
    return p.is_dir() and (p / "learner_group").is_dir() and (p / "rllib_checkpoint.json").exists()


def run_config_path(checkpoint: str | Path) -> Path:
    """The run config of an RLlib checkpoint folder: the run's ``config.yaml`` above it."""
    p = Path(checkpoint)
    c = p.parent / "config.yaml"
    if not c.exists():
        raise FileNotFoundError(f"{p}: no run config ({c}) beside it")
    return c


class RllibPolicy:
    """A trained RLlib PPO module as a batched policy: ``policy(obs) -> actions`` on Rh1Walk-v1 observations
    (numpy, (N, 105) or (105,)), deterministic (the Gaussian's mean, clipped to the action box). Loads the
    ``default_policy`` module of an algorithm checkpoint (``runs/<name>/checkpoint``); Ray need not run."""

    def __init__(self, checkpoint: str | Path, config: dict | None = None) -> None:
        import torch
        from ray.rllib.core.rl_module.rl_module import RLModule

        self.path = Path(checkpoint)
        if not is_checkpoint(self.path):
            raise FileNotFoundError(f"{self.path}: not an RLlib checkpoint folder (no learner_group/ in it)")
        self.config = config if config is not None else load_config(run_config_path(self.path))
        module_dir = self.path / "learner_group" / "learner" / "rl_module" / "default_policy"
        self.module = RLModule.from_checkpoint(str(module_dir.resolve()))
        self.module.eval()
        self._torch = torch

    @property
    def env_kwargs(self) -> dict:
        return run_config.env_kwargs(self.config["env"])

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        torch = self._torch
        x = torch.as_tensor(np.atleast_2d(obs), dtype=torch.float32)
        with torch.inference_mode():
            out = self.module.forward_inference({"obs": x})
        mean = out["action_dist_inputs"][:, : out["action_dist_inputs"].shape[1] // 2]
        a = np.clip(mean.numpy().astype(np.float64), -1.0, 1.0)
        return a.reshape((*np.shape(obs)[:-1], a.shape[-1]))


def run_from_args(args: argparse.Namespace) -> int:
    try:
        import ray
    except ImportError:
        raise SystemExit('--engine rllib needs Ray RLlib: pip install -e ".[ray]"') from None

    try:
        run = train(
            args.config,
            args.name,
            args.out,
            args.iterations,
            args.seed,
            args.resume,
            not args.no_progress,
            getattr(args, "num_env_runners", None),
            getattr(args, "address", None),
        )
    finally:
        ray.shutdown()
    print(f"run: {run}  ({(run / 'train_time.txt').read_text().strip()})")
    print(f"evaluate it:  rh1 eval --policy scripted {run / CHECKPOINT}")
    return 0


__all__ = ["RllibPolicy", "build_config", "init_ray", "is_checkpoint", "load_config", "make_vector_env", "train"]
