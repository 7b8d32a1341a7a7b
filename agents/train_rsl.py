"""PPO on Rh1Walk-v1 with rsl_rl (``rsl-rl-lib``: the runner of legged_gym, humanoid-gym, Playground).

    rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch.yaml [--name N] [--iterations K] [--minutes M]
        [--resume CKPT]

The env is :class:`rh1_env.rsl_rl_env.RslRlVecEnv`: the native batched Rh1Walk-v1, with an observation
group ``policy`` for the actor and ``critic`` (the same plus privileged state) for an asymmetric
critic. The YAML has three parts (``configs/rsl_rl/*.yaml`` document every field):

- run fields: ``seed``, ``n_envs``, ``max_iterations``, ``max_episode_length``, ``torch_threads``,
  ``init_at_random_ep_len``, ``mujoco_envs`` (the last this many of the ``n_envs`` robots simulated by MuJoCo,
  the others by ours: one policy trained on a mixed batch, :func:`rh1_env.rsl_rl_env.make_mixed`; default 0),
  ``sim_groups`` (instead: the batch as groups ``{robots, backend, sim}``, each with its own simulator and
  ``configs/sim.yaml`` settings, :func:`rh1_env.rsl_rl_env.make_groups`: domain randomisation of the contact;
  the robots add up to ``n_envs``; default none),
  ``teacher`` (optional, residual actions only: the actor is first trained by DAgger with rsl_rl's
  ``DistillationRunner``, the scripted controller as the teacher, :mod:`agents.teacher`, for ``minutes`` or
  ``iterations`` of the run's budget; then PPO goes on from it, its actor held for ``critic_warmup``
  iterations while the critic learns; ``learning_rate``, ``num_learning_epochs``, ``gradient_length``,
  ``max_grad_norm`` are the Distillation algorithm's, ``gains`` ``ScriptedGains`` fields, ``step_gain`` the
  capture-point gain the teacher asks for through the env's step action (``env.step_action``; default 0: none);
  the students' checkpoints go to ``teacher/``);
- ``env``: Rh1Walk-v1 keyword arguments (``configs/env.yaml`` fields: ``action_mode``,
  ``reference_init``, reward weights, pushes …);
- ``runner``: rsl_rl's own ``OnPolicyRunner`` train config, passed as it is (``num_steps_per_env``,
  ``save_interval``, ``obs_groups``, ``algorithm``, ``actor``, ``critic``).

Everything goes to ``runs/<name>/`` (default ``rsl_<config name>``): ``config.yaml`` as used, rsl_rl's
checkpoints ``model_<it>.pt`` and TensorBoard logs, rsl_rl's console log in ``rsl_rl.log``, and
``curve.csv``: per iteration the wall-clock time, env steps, mean episode return and length, and the
share of ended episodes that fell.
``--resume`` continues a checkpoint (model, optimiser, iteration, normaliser); ``curve.csv`` goes on from
the checkpoint's iteration (rows past it, learnt after that checkpoint was saved, are dropped first).
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import csv
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents import run_config

REPO = Path(__file__).resolve().parents[1]
DEFAULT_CONFIG = REPO / "configs" / "rsl_rl" / "scratch.yaml"
RUN_KEYS = {
    "seed",
    "n_envs",
    "max_iterations",
    "max_minutes",
    "max_episode_length",
    "torch_threads",
    "init_at_random_ep_len",
    "mujoco_envs",
    "sim_groups",
    "teacher",
}
TEACHER_KEYS = {
    "minutes",
    "iterations",
    "critic_warmup",
    "learning_rate",
    "num_learning_epochs",
    "gradient_length",
    "max_grad_norm",
    "gains",
    "step_gain",
}
RUNNER_KEYS = {"num_steps_per_env", "save_interval", "obs_groups", "algorithm", "actor", "critic"}
CURVE_FIELDS = ("iteration", "wall_s", "env_steps", "mean_return", "mean_length", "fell", "episodes")


def _check_minutes(value: Any, name: str, alternative: str = "") -> None:
    """ValueError naming ``name`` unless ``value`` is a positive number of minutes (NaN is not)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
        raise ValueError(f"{name} must be a positive number of minutes{alternative}, got {value!r}")


def load_config(path: str | Path | dict | None = None) -> dict:
    """An rsl_rl run's YAML (or the same dict), checked, defaults filled in; errors name the field."""
    if isinstance(path, dict):
        cfg, where = copy.deepcopy(path), "config"
    else:
        where = str(DEFAULT_CONFIG if path is None else path)
        with open(where) as fh:
            cfg = yaml.safe_load(fh)
    if not isinstance(cfg, dict):
        raise ValueError(f"{where}: an rsl_rl config must be a mapping")
    unknown = set(cfg) - RUN_KEYS - {"env", "runner"}
    if unknown:
        raise ValueError(f"{where}: unknown field(s) {sorted(unknown)}; known: {sorted(RUN_KEYS | {'env', 'runner'})}")
    out: dict[str, Any] = {
        "seed": 0,
        "n_envs": 64,
        "max_iterations": 1000,
        "max_episode_length": 1000,
        "torch_threads": 2,
        "init_at_random_ep_len": True,
        "max_minutes": None,
        "mujoco_envs": 0,
        "sim_groups": None,
        "teacher": None,
        **cfg,
    }
    if out["max_minutes"] is not None:
        _check_minutes(out["max_minutes"], f"{where}: max_minutes", " or null")
    for key in ("seed", "n_envs", "max_iterations", "max_episode_length", "torch_threads"):
        v = out[key]
        if isinstance(v, bool) or not isinstance(v, int) or v < (0 if key == "seed" else 1):
            kind = "non-negative" if key == "seed" else "positive"
            raise ValueError(f"{where}: {key} must be a {kind} integer, got {v!r}")
    k = out["mujoco_envs"]
    if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k <= out["n_envs"]:
        raise ValueError(f"{where}: mujoco_envs must be an integer in [0, n_envs = {out['n_envs']}], got {k!r}")
    if k and "backend" in (out.get("env") or {}):
        raise ValueError(f"{where}: env.backend and mujoco_envs exclude each other (mujoco_envs sets each robot's)")
    if not isinstance(out["init_at_random_ep_len"], bool):
        raise ValueError(f"{where}: init_at_random_ep_len must be true or false")
    for key in ("env", "runner"):
        if not isinstance(out.get(key, {}), dict):
            raise ValueError(f"{where}: {key} must be a mapping")
    runner = dict(out.get("runner", {}))
    unknown = set(runner) - RUNNER_KEYS
    if unknown:
        raise ValueError(f"{where}: unknown runner field(s) {sorted(unknown)}; known: {sorted(RUNNER_KEYS)}")
    missing = {"algorithm", "actor", "critic"} - set(runner)
    if missing:
        raise ValueError(f"{where}: runner needs {sorted(missing)} (rsl_rl's class_name and arguments)")
    for key in ("algorithm", "actor", "critic"):
        if not isinstance(runner[key], dict) or "class_name" not in runner[key]:
            raise ValueError(f"{where}: runner.{key} must be a mapping with a class_name")
    runner.setdefault("num_steps_per_env", 24)
    runner.setdefault("save_interval", 50)
    runner.setdefault("obs_groups", {"actor": ["policy"], "critic": ["critic"]})
    out["runner"] = runner
    out["env"] = dict(out.get("env", {}))
    run_config.check_env(out["env"], where)
    if out["sim_groups"] is not None:
        if k:
            raise ValueError(f"{where}: sim_groups and mujoco_envs exclude each other (a group names its backend)")
        if "backend" in out["env"]:
            raise ValueError(f"{where}: env.backend and sim_groups exclude each other (a group names its backend)")
        from rh1_env.rsl_rl_env import check_groups

        out["sim_groups"] = check_groups(
            out["sim_groups"], out["env"].get("sim_config"), out["n_envs"], f"{where}: sim_groups"
        )
    out["teacher"] = _check_teacher(out["teacher"], where, out)
    return out


def _check_teacher(t: Any, where: str, cfg: dict) -> dict | None:
    """The ``teacher`` section (DAgger from the scripted controller before PPO, :mod:`agents.teacher`), checked,
    defaults filled in; None when absent."""
    if t is None:
        return None
    if not isinstance(t, dict):
        raise ValueError(f"{where}: teacher must be a mapping or null")
    unknown = set(t) - TEACHER_KEYS
    if unknown:
        raise ValueError(f"{where}: unknown teacher field(s) {sorted(unknown)}; known: {sorted(TEACHER_KEYS)}")
    if "minutes" not in t and "iterations" not in t:
        raise ValueError(f"{where}: teacher.minutes or teacher.iterations is needed (the DAgger phase's length)")
    t = {
        "minutes": None,
        "iterations": None,
        "critic_warmup": 0,
        "learning_rate": 1.0e-3,
        "num_learning_epochs": 5,
        "gradient_length": 4,
        "max_grad_norm": 1.0,
        "gains": None,
        "step_gain": 0.0,
        **t,
    }
    if t["minutes"] is not None:
        _check_minutes(t["minutes"], f"{where}: teacher.minutes")
        if cfg["max_minutes"] is not None and not t["minutes"] < cfg["max_minutes"]:
            raise ValueError(
                f"{where}: teacher.minutes ({t['minutes']}) must be below max_minutes ({cfg['max_minutes']})"
            )
    n = t["iterations"]
    if n is not None and (isinstance(n, bool) or not isinstance(n, int) or not 1 <= n < cfg["max_iterations"]):
        raise ValueError(
            f"{where}: teacher.iterations must be an integer in [1, max_iterations = {cfg['max_iterations']}), "
            f"got {n!r}"
        )
    for key, low in (("critic_warmup", 0), ("num_learning_epochs", 1), ("gradient_length", 1)):
        v = t[key]
        if isinstance(v, bool) or not isinstance(v, int) or v < low:
            raise ValueError(f"{where}: teacher.{key} must be an integer ≥ {low}, got {v!r}")
    for key in ("learning_rate", "max_grad_norm"):
        v = t[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
            raise ValueError(f"{where}: teacher.{key} must be a positive number, got {v!r}")
    if t["gains"] is not None and not isinstance(t["gains"], dict):
        raise ValueError(f"{where}: teacher.gains must be a mapping of ScriptedGains fields or null")
    if t["gains"] is not None:  # named here, before an env is built (agents.teacher uses the same parser)
        from agents.policies import scripted_gains
        from agents.scripted import ScriptedPolicy

        scripted_gains(t["gains"], ScriptedPolicy.default_gains_v1(), f"{where}: teacher.gains")
    g = t["step_gain"]
    if isinstance(g, bool) or not isinstance(g, (int, float)) or not 0.0 <= g <= 2.0:
        raise ValueError(f"{where}: teacher.step_gain must be a number in [0, 2], got {g!r}")
    if g > 0 and not float(cfg["env"].get("step_action", 0.0)) > 0:
        raise ValueError(f"{where}: teacher.step_gain needs env.step_action > 0 (the step action it teaches)")
    if cfg["env"].get("action_mode", "residual") != "residual":
        raise ValueError(
            f"{where}: teacher needs env.action_mode residual (the scripted controller's actions are "
            f"offsets on the reference), got {cfg['env']['action_mode']!r}"
        )
    return t


def _teacher_cfg(cfg: dict) -> dict:
    """rsl_rl's ``DistillationRunner`` config for the ``teacher`` phase: the PPO actor's network as the student,
    :class:`agents.teacher.ScriptedTeacher` as the teacher, the same rollout length."""
    t, r = cfg["teacher"], cfg["runner"]
    return {
        "num_steps_per_env": r["num_steps_per_env"],
        "save_interval": r["save_interval"],
        "obs_groups": {"student": list(r["obs_groups"]["actor"]), "teacher": ["policy"]},
        "algorithm": {
            "class_name": "Distillation",
            "num_learning_epochs": t["num_learning_epochs"],
            "gradient_length": t["gradient_length"],
            "learning_rate": float(t["learning_rate"]),
            "max_grad_norm": float(t["max_grad_norm"]),
            "loss_type": "mse",
        },
        "student": copy.deepcopy(r["actor"]),
        "teacher": {
            "class_name": "agents.teacher:ScriptedTeacher",
            "gains": t["gains"],
            "step_gain": float(t["step_gain"]),
        },
        "logger": "tensorboard",
        "check_for_nan": True,
        "run_name": None,
    }


def make_env(cfg: dict, n_envs: int | None = None, seed: int | None = None):
    """The run's rsl_rl ``VecEnv``: ``n_envs`` robots, the last ``mujoco_envs`` on MuJoCo (a mixed batch), or
    the ``sim_groups`` (each group its own simulator settings)."""
    from rh1_env.rsl_rl_env import RslRlVecEnv, make_groups, make_mixed

    n = int(cfg["n_envs"] if n_envs is None else n_envs)
    if cfg.get("sim_groups"):
        if n != int(cfg["n_envs"]):
            raise ValueError(f"n_envs: a run with sim_groups has its groups' {cfg['n_envs']} robots, not {n}")
        return make_groups(
            cfg["sim_groups"],
            seed=int(cfg["seed"] if seed is None else seed),
            max_episode_length=int(cfg["max_episode_length"]),
            **run_config.env_kwargs(cfg["env"]),
        )
    if cfg.get("mujoco_envs", 0):
        return make_mixed(
            n,
            int(cfg["mujoco_envs"]),
            seed=int(cfg["seed"] if seed is None else seed),
            max_episode_length=int(cfg["max_episode_length"]),
            **run_config.env_kwargs(cfg["env"]),
        )
    return RslRlVecEnv(
        n,
        seed=int(cfg["seed"] if seed is None else seed),
        max_episode_length=int(cfg["max_episode_length"]),
        parallel=n > 1,
        **run_config.env_kwargs(cfg["env"]),
    )


def _freeze_actor(alg, freeze: bool, schedule: str) -> None:
    """Hold PPO's actor (a student from the teacher phase) while its fresh critic learns the values
    (``teacher.critic_warmup`` iterations): no gradient reaches the actor, and the learning rate stays fixed
    (with the actor held, the adaptive schedule would see KL 0 and raise it every update)."""
    for p in alg._raw_actor.parameters():
        p.requires_grad_(not freeze)
    alg.schedule = "fixed" if freeze else schedule


def _train_cfg(cfg: dict) -> dict:
    tc = copy.deepcopy(cfg["runner"])
    tc.update(logger="tensorboard", check_for_nan=True, run_name=None)
    return tc


class _TimeUp(Exception):
    """Raised from the iteration callback when ``max_minutes`` of training are spent."""


class Curve:
    """Episode returns, lengths and falls per iteration, from the env's extras (the runner's own
    buffers hold only the last 100 episodes)."""

    def __init__(self, path: Path, wall0: float = 0.0, steps0: int = 0) -> None:
        self.path = path
        self.wall0, self.steps0 = wall0, steps0
        new = not path.exists()
        self.fh = open(path, "a", newline="")
        self.w = csv.writer(self.fh)
        if new:
            self.w.writerow(CURVE_FIELDS)
        self._ret = None
        self._rets: list[float] = []
        self._lens: list[float] = []
        self._fell: list[float] = []
        self._len = None

    def step(self, reward, done, fell_flags) -> None:
        r = reward.numpy().astype(float)
        if self._ret is None:
            self._ret = np.zeros_like(r)
            self._len = np.zeros_like(r)
        self._ret += r
        self._len += 1
        d = done.numpy().astype(bool)
        if d.any():
            self._rets.extend(self._ret[d].tolist())
            self._lens.extend(self._len[d].tolist())
            self._ret[d] = 0.0
            self._len[d] = 0.0
        if fell_flags is not None:
            self._fell.extend(fell_flags.numpy().tolist())

    def row(self, it: int, wall: float, steps: int) -> dict:
        n = len(self._rets)
        row = {
            "iteration": it,
            "wall_s": round(self.wall0 + wall, 2),
            "env_steps": self.steps0 + steps,
            "mean_return": round(float(np.mean(self._rets)), 3) if n else "",
            "mean_length": round(float(np.mean(self._lens)), 1) if n else "",
            "fell": round(float(np.mean(self._fell)), 4) if self._fell else "",
            "episodes": n,
        }
        self.w.writerow([row[k] for k in CURVE_FIELDS])
        self.fh.flush()
        self._rets, self._lens, self._fell = [], [], []
        return row


def _resume_curve(path: Path, iteration: int | None) -> tuple[float, int]:
    """Keep ``curve.csv``'s rows up to the resumed checkpoint's ``iteration`` and drop the later ones (they were
    learnt after that checkpoint was saved, and are lost with the run that wrote them); return the wall time
    and env steps of the last row kept, from which the resumed run counts on."""
    if not path.exists():
        return 0.0, 0
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if iteration is not None:
        kept = [r for r in rows if int(r["iteration"]) <= iteration]
        if len(kept) < len(rows):
            with open(path, "w", newline="") as fh:
                w = csv.DictWriter(fh, CURVE_FIELDS)
                w.writeheader()
                w.writerows(kept)
        rows = kept
    return (float(rows[-1]["wall_s"]), int(rows[-1]["env_steps"])) if rows else (0.0, 0)


def saved_checkpoints(
    run: str | Path, teacher: bool = False
) -> tuple[dict[int, dict[str, str]], list[tuple[int, Path]]]:
    """A run folder's ``curve.csv`` rows by iteration, and its saved ``model_<iteration>.pt`` files (with
    ``teacher``, also a DAgger phase's students in ``teacher/``, :mod:`agents.teacher`) as (iteration, path) in
    iteration order, only those with a curve row: a checkpoint's wall clock and env steps are its row's. The one
    reader of checkpoints against the training clock, for ``benchmarks/pick_checkpoint.py`` and
    ``benchmarks/time_to_goal.py``. ValueError naming the run if the curve is missing or empty, or no checkpoint
    has a row."""
    run = Path(run)
    curve = run / "curve.csv"
    if not curve.is_file():
        raise ValueError(f"{run}: no curve.csv")
    with open(curve, newline="") as fh:
        rows = {int(r["iteration"]): r for r in csv.DictReader(fh)}
    if not rows:
        raise ValueError(f"{curve} has no rows")
    files = [*run.glob("model_*.pt"), *(run.glob("teacher/model_*.pt") if teacher else ())]
    saved = sorted((int(p.stem[6:]), p) for p in files if p.stem[6:].isdigit())
    saved = [(it, p) for it, p in saved if it in rows]
    if not saved:
        raise ValueError(f"{run}: no model_<iteration>.pt whose iteration is in curve.csv")
    return rows, saved


def train(
    config: str | Path | dict | None = None,
    name: str | None = None,
    out: str | Path = "runs",
    iterations: int | None = None,
    seed: int | None = None,
    resume: str | Path | None = None,
    progress: bool = True,
    minutes: float | None = None,
) -> Path:
    """Train (or resume) one rsl_rl PPO run on Rh1Walk-v1; returns its folder (module doc). ``iterations``,
    ``seed`` and ``minutes`` override the config's ``max_iterations``, ``seed`` and ``max_minutes``."""
    import torch
    from rsl_rl.runners import OnPolicyRunner
    from tqdm import tqdm

    cfg = load_config(config)
    if minutes is not None:
        _check_minutes(minutes, "minutes")
        cfg["max_minutes"] = float(minutes)
    if iterations is not None:
        cfg["max_iterations"] = int(iterations)
    if seed is not None:
        cfg["seed"] = int(seed)
    name = name or (f"rsl_{Path(config).stem}" if isinstance(config, (str, Path)) else "rsl_rl")
    run = Path(out) / name
    run.mkdir(parents=True, exist_ok=True)
    with open(run / "config.yaml", "w") as fh:
        yaml.safe_dump(cfg, fh, sort_keys=False)
    torch.set_num_threads(int(cfg["torch_threads"]))
    torch.manual_seed(int(cfg["seed"]))
    env = make_env(cfg)
    console = open(run / "rsl_rl.log", "a", buffering=1)
    with contextlib.redirect_stdout(console):
        runner = OnPolicyRunner(env, _train_cfg(cfg), log_dir=str(run), device="cpu")
        if resume is not None:
            runner.load(str(resume))
    wall0, steps0 = (0.0, 0)
    if resume is not None:
        wall0, steps0 = _resume_curve(run / "curve.csv", runner.current_learning_iteration)
    if resume is None and (run / "curve.csv").exists():
        (run / "curve.csv").unlink()
    curve = Curve(run / "curve.csv", wall0, steps0)
    n_iter = int(cfg["max_iterations"])
    per_iter = int(cfg["runner"]["num_steps_per_env"]) * env.num_envs
    bar = tqdm(total=n_iter, desc=f"rsl_rl PPO {name}", unit="it", disable=not progress, dynamic_ncols=True)

    # episode statistics from every env step (wrapping the env's step keeps the runner untouched)
    env_step = env.step

    def step(actions):
        obs, rew, done, extras = env_step(actions)
        curve.step(rew, done, extras["log"].get("/episode/fell"))
        return obs, rew, done, extras

    env.step = step  # type: ignore[method-assign]
    t0 = time.perf_counter()
    count = {"all": 0, "ppo": 0}
    limit = cfg["max_minutes"]
    teacher = cfg["teacher"] if resume is None else None  # a resumed run has had its teacher phase

    def on_iteration(r, it, loss, stats, phase: str = "ppo", phase_limit: float | None = None) -> None:
        count["all"] += 1
        count[phase] = count.get(phase, 0) + 1
        row = curve.row(it, time.perf_counter() - t0, count["all"] * per_iter)
        bar.update(1)
        if row["mean_return"] != "":
            bar.set_postfix(ret=row["mean_return"], len=row["mean_length"], fell=row["fell"], refresh=False)
        if phase == "ppo" and frozen and count["ppo"] >= int(teacher["critic_warmup"]):
            _freeze_actor(r.alg, False, schedule)
            frozen.clear()
        if limit is not None and row["wall_s"] - wall0 >= 60.0 * limit:
            raise _TimeUp
        if phase_limit is not None and row["wall_s"] - wall0 >= 60.0 * phase_limit:
            raise _TimeUp

    frozen: list[bool] = []
    schedule = cfg["runner"]["algorithm"].get("schedule", "adaptive")
    if teacher is not None:
        # DAgger from the scripted controller (agents.teacher), then PPO from the student's weights
        from rsl_rl.runners import DistillationRunner

        with contextlib.redirect_stdout(console):
            teach = DistillationRunner(env, _teacher_cfg(cfg), log_dir=str(run / "teacher"), device="cpu")
        teach.alg._raw_teacher.attach(env)
        teach.alg.teacher_loaded = True  # the scripted teacher has no parameters to load
        minutes_t = None if teacher["minutes"] is None else float(teacher["minutes"])
        teach.iteration_callbacks.append(
            lambda r, it, loss, stats: on_iteration(r, it, loss, stats, "teacher", minutes_t)
        )
        with contextlib.redirect_stdout(console):
            try:
                teach.learn(
                    int(teacher["iterations"] or n_iter), init_at_random_ep_len=bool(cfg["init_at_random_ep_len"])
                )
            except _TimeUp:  # teacher.minutes spent: PPO goes on from the student
                pass
        teach.save(str(run / "teacher" / "final_model.pt"))  # playable: its config.yaml is beside it
        with open(run / "teacher" / "config.yaml", "w") as fh:
            yaml.safe_dump(cfg, fh, sort_keys=False)
        runner.alg._raw_actor.load_state_dict(teach.alg._raw_student.state_dict())
        runner.current_learning_iteration = teach.current_learning_iteration  # one iteration count for the run
        if int(teacher["critic_warmup"]) > 0:
            _freeze_actor(runner.alg, True, schedule)
            frozen.append(True)
    runner.iteration_callbacks.append(on_iteration)
    # rsl_rl's per-iteration console block goes to rsl_rl.log (line-buffered); the bar stays clean
    with contextlib.redirect_stdout(console):
        try:
            runner.learn(
                max(0, n_iter - count["all"]),
                init_at_random_ep_len=bool(cfg["init_at_random_ep_len"]) and resume is None and teacher is None,
            )
        except _TimeUp:  # max_minutes spent: keep what was learnt
            pass
    bar.close()
    wall = time.perf_counter() - t0
    done = count["all"] * per_iter
    runner.save(str(run / "final_model.pt"))
    runner.save(str(run / f"model_{runner.current_learning_iteration}.pt"))
    with open(run / "train_time.txt", "w") as fh:
        fh.write(f"{wall:.1f} s for {done} steps ({done / wall:.0f} steps/s) this time; curve.csv: the whole run\n")
    console.close()
    env.close()
    return run


def plot_curves(runs: dict[str, str | Path], out: str | Path, smooth: int = 20) -> Path:
    """PNG of runs' ``curve.csv`` against wall-clock minutes: mean episode return, mean episode length and the
    share of ended episodes that fell (training episodes, stochastic policy), a ``smooth``-iteration mean.
    ``runs``: label → a run folder or a curve CSV itself (``docs/curves/<run>.csv``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for label, run in runs.items():
        path = Path(run) if Path(run).suffix == ".csv" else Path(run) / "curve.csv"
        with open(path, newline="") as fh:
            rows = [r for r in csv.DictReader(fh) if r["mean_return"] != ""]
        t = np.array([float(r["wall_s"]) for r in rows]) / 60.0
        k = np.ones(smooth) / smooth
        for ax, key in zip(axes, ("mean_return", "mean_length", "fell"), strict=True):
            y = np.array([float(r[key]) if r[key] != "" else np.nan for r in rows])
            if len(y) >= smooth:
                ax.plot(t[smooth - 1 :], np.convolve(np.nan_to_num(y), k, mode="valid"), label=label)
            else:
                ax.plot(t, y, label=label)
    axes[0].set_ylabel("episode return")
    axes[1].set_ylabel("episode length (steps)")
    axes[2].set_ylabel("ended by a fall")
    axes[2].set_xlabel("wall-clock training time (min), this 2-core machine")
    axes[0].legend(fontsize=8)
    axes[0].set_title("rsl_rl PPO on Rh1Walk-v1 (training episodes)")
    fig.tight_layout()
    out = Path(out)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def run_config_path(checkpoint: str | Path) -> Path:
    """The run config of an rsl_rl checkpoint: ``<stem>.yaml`` beside it (a shipped policy), else the run's
    ``config.yaml`` in its folder. FileNotFoundError naming the checkpoint if it is not there (before, a missing
    checkpoint read as a missing config)."""
    p = Path(checkpoint)
    if not p.is_file():
        raise FileNotFoundError(f"{p}: no such checkpoint")
    for c in (p.with_suffix(".yaml"), p.parent / "config.yaml"):
        if c.exists():
            return c
    raise FileNotFoundError(f"{p}: no run config ({p.with_suffix('.yaml').name} or config.yaml) beside it")


class RslRlPolicy:
    """A trained rsl_rl actor as a batched policy: ``policy(obs) -> actions`` on Rh1Walk-v1 observations
    (numpy, (N, 105)), deterministic (the Gaussian's mean). Loads ``model_<it>.pt`` or ``final_model.pt``
    with its run config (:func:`run_config_path`)."""

    def __init__(self, checkpoint: str | Path, config: dict | None = None) -> None:
        import torch
        from rsl_rl.utils import resolve_class
        from tensordict import TensorDict

        self.path = Path(checkpoint)
        cfg = config if config is not None else load_config(run_config_path(self.path))
        self.config = cfg
        actor_cls, actor_cfg = resolve_class(cfg["runner"]["actor"])
        groups = {"actor": list(cfg["runner"]["obs_groups"]["actor"])}
        from rh1_env.command_core import OBS_SIZE_V1, action_size
        from rh1_env.rsl_rl_env import PRIVILEGED_SIZE

        sizes = {"policy": OBS_SIZE_V1, "critic": OBS_SIZE_V1 + PRIVILEGED_SIZE}
        dummy = TensorDict({g: torch.zeros(1, sizes[g]) for g in sizes}, batch_size=[1])
        self.num_actions = action_size(21, float(cfg["env"].get("step_action", 0.0)))
        self.actor = actor_cls(dummy, groups, "actor", self.num_actions, **actor_cfg)
        state = torch.load(self.path, map_location="cpu", weights_only=False)
        # a PPO checkpoint, or one of a teacher phase's (its student has the actor's network)
        self.actor.load_state_dict(state["actor_state_dict" if "actor_state_dict" in state else "student_state_dict"])
        self.actor.eval()
        self._td = TensorDict
        self._torch = torch
        if any(g != "policy" for g in groups["actor"]):
            raise ValueError(f"{self.path}: the actor must see only the 'policy' group, got {groups['actor']}")

    @property
    def env_kwargs(self) -> dict:
        return run_config.env_kwargs(self.config["env"])

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        torch = self._torch
        x = torch.as_tensor(np.atleast_2d(obs), dtype=torch.float32)
        with torch.inference_mode():
            a = self.actor(self._td({"policy": x}, batch_size=[x.shape[0]]))
        return a.numpy().astype(np.float64).reshape((*np.shape(obs)[:-1], self.num_actions))


def run_from_args(args: argparse.Namespace) -> int:
    run = train(
        args.config, args.name, args.out, args.iterations, args.seed, args.resume, not args.no_progress, args.minutes
    )
    print(f"run: {run}  ({(run / 'train_time.txt').read_text().strip()})")
    print(f"evaluate it:  rh1 eval --policy {run / 'final_model.pt'}")
    return 0


__all__ = ["RslRlPolicy", "load_config", "make_env", "plot_curves", "train"]
