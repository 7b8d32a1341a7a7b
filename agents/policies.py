"""Controllers as policies (batched or single obs → action) for ``rh1 eval`` and ``rh1 view``: the zero
action, the scripted ZMP stabiliser (with other gains too), SB3 checkpoints (``.zip``), rsl_rl ones
(``.pt``) and RLlib checkpoint folders. The trainers and the CLI import from here; nothing here imports the CLI."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np


def scripted_gains(spec: str | Mapping[str, Any], base=None, where: str = "scripted gains"):
    """``"k_com=0.4,k_zmp=0.4,leak=8"``, or the same as a mapping (a YAML's ``gains:``) → ``base`` (default:
    ScriptedPolicy's default :class:`ScriptedGains`) with those fields changed; a bad field or value raises
    ``ValueError`` naming it, after ``where``."""
    from dataclasses import fields, replace

    from agents.scripted import ScriptedPolicy

    base = ScriptedPolicy.default_gains() if base is None else base
    known = {f.name: f.type for f in fields(base)}
    if isinstance(spec, str):
        items = []
        for item in filter(None, (x.strip() for x in spec.split(","))):
            key, eq, val = item.partition("=")
            key = key.strip()
            if not eq or key not in known:
                raise ValueError(f"{where}: {item!r} is not FIELD=VALUE with FIELD one of {sorted(known)}")
            items.append((key, val))
    else:
        unknown = set(spec) - set(known)
        if unknown:
            raise ValueError(f"{where}: unknown field(s) {sorted(unknown)}; known: {sorted(known)}")
        items = list(spec.items())
    changes = {}
    for key, val in items:
        if known[key] in (bool, "bool"):
            text = str(val).strip().lower()
            if text not in ("true", "false"):
                raise ValueError(f"{where}: {key} must be true or false, got {val!r}")
            changes[key] = text == "true"
            continue
        try:
            changes[key] = float(val)
        except (TypeError, ValueError):
            raise ValueError(f"{where}: {key} must be a number, got {val!r}") from None
        if not np.isfinite(changes[key]) or changes[key] < 0:
            raise ValueError(f"{where}: {key} must be finite and ≥ 0, got {val!r}")
    return replace(base, **changes)


class SB3Policy:
    """A stable-baselines3 checkpoint (``.zip``) as obs → action, with its ``VecNormalize`` statistics
    (``<stem>_vecnormalize.pkl`` or ``vecnormalize.pkl`` beside it) applied to the observations and,
    if its run config says ``base: scripted``, the scripted controller's action added."""

    def __init__(self, path: Path, env) -> None:
        import pickle

        from stable_baselines3 import PPO

        from agents.scripted import ScriptedPolicy
        from agents.train_ppo import run_config_for

        self.model = PPO.load(path, device="cpu")
        want, have = self.model.observation_space.shape, env.observation_space.shape
        if want != have:
            raise ValueError(
                f"{path}: the policy expects observations of shape {want}, the env gives {have} "
                "(a Rh1Walk-v0 policy needs --env v0)"
            )
        from agents.train_ppo import vecnormalize_path

        stats = vecnormalize_path(path)
        if not stats.exists():
            stats = path.with_name("vecnormalize.pkl")
        self.norm = None
        if stats.exists():
            with open(stats, "rb") as fh:
                vn = pickle.load(fh)
            self.norm = (vn.obs_rms.mean, np.sqrt(vn.obs_rms.var + vn.epsilon), vn.clip_obs)
        cfg = run_config_for(path)
        self.base = ScriptedPolicy(env) if cfg is not None and cfg["base"] == "scripted" else None
        self.gain = 1.0 if cfg is None else float(cfg["policy_gain"])
        self.shift_gain = 0.0 if cfg is None else float(cfg["shift_gain"])
        n_act = env.action_space.shape[0]
        if self.base is not None:
            from agents.train_ppo import policy_outputs

            n_act = policy_outputs(n_act, self.gain, self.shift_gain)
        if self.model.action_space.shape != (n_act,):
            raise ValueError(
                f"{path}: the policy gives actions of shape {self.model.action_space.shape}, its run config "
                f"(base {cfg and cfg['base']}, shift_gain {self.shift_gain:g}) needs ({n_act},)"
            )

    def __call__(self, obs):
        raw = obs
        if self.norm is not None:
            mean, std, clip = self.norm
            obs = np.clip((obs - mean) / std, -clip, clip)
        action, _ = self.model.predict(obs.astype(np.float32), deterministic=True)
        if self.base is not None:
            from agents.train_ppo import residual_action

            action = residual_action(self.base, action, raw, self.gain, self.shift_gain)
        return action

    def reset(self) -> None:
        if self.base is not None:
            self.base.reset()


def make_policy(name: str, env, seed: int = 0):
    """``zero``, ``scripted``, ``random``, the path of an SB3 checkpoint (``.zip``) or of an rsl_rl one
    (``.pt``, with its run's ``config.yaml`` beside it) or an RLlib checkpoint folder (``runs/<name>/checkpoint``,
    the run's ``config.yaml`` above it) → a callable obs → action.
    ``scripted:k_com=0.4,k_zmp=0.4,leak=8`` is the scripted controller with other stabiliser gains
    (:class:`agents.scripted.ScriptedGains` fields; the rest keep ScriptedPolicy's defaults)."""
    from agents.scripted import ScriptedPolicy

    if name.startswith("scripted:"):
        return ScriptedPolicy(env, scripted_gains(name.partition(":")[2]))
    if name == "zero":
        return lambda obs: np.zeros(env.action_space.shape, dtype=np.float32)
    if name == "scripted":
        return ScriptedPolicy(env)
    if name == "random":
        rng = np.random.default_rng(seed)
        return lambda obs: rng.uniform(-1.0, 1.0, env.action_space.shape)
    path = Path(name)
    if path.is_dir():
        from agents.train_rllib import is_checkpoint

        if not is_checkpoint(path):
            raise SystemExit(f"--policy: {name!r} is a folder but not an RLlib checkpoint (no learner_group/ in it)")
        return RllibPolicy(path, env)
    if not path.exists():
        raise SystemExit(
            f"--policy: {name!r} is neither zero, scripted, scripted:GAINS, random nor an existing checkpoint file"
        )
    if path.suffix == ".pt":
        return RslRlPolicy(path, env)
    return SB3Policy(path, env)


# what a policy acts in (checked, and passed to the env it is evaluated in); rewards and episode conditions are not
POLICY_ENV = (
    "action_mode",
    "residual_scale",
    "feedforward",
    "kp_leg",
    "kd_leg",
    "kp_upper",
    "kd_upper",
    "capture_point_gain",
    "capture_point_deadband",
    "capture_point_max",
    "step_action",
    "step_action_deadband",
    "gait_timing",
    "sim_config",
)


def policy_env_kwargs(spec: str) -> dict:
    """The env settings a controller acts in (``POLICY_ENV`` fields): an rsl_rl checkpoint's (``.pt``) from its
    run's ``config.yaml``, else none (the defaults)."""
    if Path(spec).is_dir():
        from agents.train_rllib import is_checkpoint, load_config, run_config_path

        if is_checkpoint(spec):
            cfg = load_config(run_config_path(spec))
            return {k: (tuple(v) if isinstance(v, list) else v) for k, v in cfg["env"].items() if k in POLICY_ENV}
    if str(spec).endswith(".pt"):
        from agents.train_rsl import load_config, run_config_path

        cfg = load_config(run_config_path(spec))
        return {k: (tuple(v) if isinstance(v, list) else v) for k, v in cfg["env"].items() if k in POLICY_ENV}
    return {}


def policy_vector_env(spec: str, n: int, **env_kwargs):
    """The evaluation loops' batch: n Rh1Walk-v1 robots in the settings the controller ``spec`` acts in
    (:func:`policy_env_kwargs`), ``env_kwargs`` over them (``backend``, ``parallel``, pushes, …), with no
    truncation (``max_episode_steps=None``) and no footsteps in ``info``; a policy checks its settings against
    it (:func:`make_policy`)."""
    from rh1_env.command_env import Rh1WalkV1VectorEnv

    env = Rh1WalkV1VectorEnv(n, max_episode_steps=None, **{**policy_env_kwargs(spec), **env_kwargs})
    env.core.footsteps_in_info = False
    return env


class _CheckpointPolicy:
    """A trained actor as obs → action, deterministic; its run's env settings (``POLICY_ENV``: ``action_mode``,
    ``residual_scale``, …) must be those of the env it plays in, else ``ValueError`` names the first that
    differs (rewards and episode conditions may differ: evaluation does not read them)."""

    def __init__(self, actor, path: Path, env=None) -> None:
        self.actor = actor
        if env is not None:
            cfg = env.unwrapped.config if hasattr(env, "unwrapped") else env.config
            for key, val in actor.env_kwargs.items():
                if key not in POLICY_ENV:
                    continue
                have = getattr(cfg, key, None)
                same = _SAME.get(key, _same)
                # an env's sim_config of None is configs/sim.yaml, compared as the settings it loads
                if (have is not None or key == "sim_config") and not same(have, val):
                    raise ValueError(
                        f"{path}: the policy was trained with {key} = {val!r}, the env has {have!r}; "
                        f"make the env with the run's env settings (policy_env_kwargs)"
                    )
        self.env_kwargs = actor.env_kwargs

    def __call__(self, obs):
        return self.actor(obs)


class RslRlPolicy(_CheckpointPolicy):
    """An rsl_rl checkpoint (``model_<it>.pt`` or ``final_model.pt`` of ``rh1 train --trainer rsl_rl``)."""

    def __init__(self, path: Path, env=None) -> None:
        from agents.train_rsl import RslRlPolicy as _Actor

        super().__init__(_Actor(path), path, env)


class RllibPolicy(_CheckpointPolicy):
    """An RLlib checkpoint folder (``runs/<name>/checkpoint`` of ``rh1 train --engine rllib``)."""

    def __init__(self, path: Path, env=None) -> None:
        from agents.train_rllib import RllibPolicy as _Actor

        super().__init__(_Actor(path), path, env)


def _timing(t: dict) -> tuple[float, ...]:
    """A ``gait_timing`` mapping resolved over ``configs/gait.yaml`` as Rh1Walk-v1 resolves it
    (:func:`rh1_env.command_core.timed_gait`): the t_single, t_double and min_t_single it plays."""
    from rh1_env.command_core import timed_gait
    from rh1_env.core import GAIT_TIMING

    p = timed_gait(dict(t))
    return tuple(float(getattr(p, k)) for k in GAIT_TIMING)


def _same_timing(a, b) -> bool:
    """The same rhythm, however it is written: {t_single: 0.4} is {t_single: 0.4, t_double: 0.15} at
    configs/gait.yaml's t_double."""
    try:
        return _timing(a) == _timing(b)
    except (TypeError, ValueError):
        return a == b


def _same_sim(a, b) -> bool:
    """The same simulator settings, however they are given (None: ``configs/sim.yaml``; a path; a dict of the
    sections that change, over the defaults): ``dynamics.SimConfig.load`` of each is compared."""
    from dynamics.simulator import SimConfig

    return SimConfig.load(a) == SimConfig.load(b)


def _same(a, b) -> bool:
    try:
        return bool(np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float)))
    except (TypeError, ValueError):
        return a == b


_SAME = {"gait_timing": _same_timing, "sim_config": _same_sim}  # POLICY_ENV fields not compared by _same


__all__ = [
    "POLICY_ENV",
    "RllibPolicy",
    "RslRlPolicy",
    "SB3Policy",
    "make_policy",
    "policy_env_kwargs",
    "policy_vector_env",
    "scripted_gains",
]
