"""rsl_rl's ``VecEnv`` over the native batched Rh1Walk-v1 (``rsl-rl-lib`` 5+, TensorDict observations).

    from rh1_env.rsl_rl_env import RslRlVecEnv
    env = RslRlVecEnv(64, seed=0, action_mode="pose", reference_init=[0.0, 4.0])
    runner = rsl_rl.runners.OnPolicyRunner(env, train_cfg, log_dir, device="cpu")

N robots step in one compiled call (:class:`rh1_env.command_env.Rh1WalkV1VectorEnv`); this adapter only
moves arrays into torch. Observation groups (for rsl_rl's ``obs_groups``):

- ``policy``: the 105 numbers of Rh1Walk-v1's observation (``observation_structure``);
- ``critic``: the same plus :data:`PRIVILEGED` (12 numbers the robot could not measure: the COG velocity,
  the push force acting now, the 3-D floor force on each foot), for an asymmetric actor-critic.

Episodes end by a fall (terminated) or at ``max_episode_length`` steps (``extras["time_outs"]``, which
rsl_rl bootstraps); robots that end are reset in the same step (``extras["final_obs"]`` holds their
last observation). ``episode_length_buf`` is the time-limit counter, so the runner's
``init_at_random_ep_len`` spreads the first time-outs. ``extras["log"]`` carries the reward terms
(``/reward/<term>``, per step) and, for the episodes that ended, ``/episode/fell`` (1 fell, 0 timed out).
Same seed, same numbers: the environment is deterministic; torch on the CPU is too for a given thread
count.

:func:`make_mixed` makes a mixed batch, some robots on our simulator and the others on MuJoCo, as one
``VecEnv`` (:class:`ConcatVecEnv`): each robot has the numbers it has in a batch of its own simulator (tested).
:func:`make_groups` makes a batch of groups, each with its own simulator settings (domain randomisation of the
contact: floor, friction, joint stops, time step).
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from dynamics.simulator import MEAS_FEET

from .command_env import MAX_EPISODE_STEPS_V1, Rh1WalkV1VectorEnv
from .core import REWARD_TERMS_V1

PRIVILEGED = (
    ("com_vel", 3, "COG velocity (vx, vy heading frame; ωz of the pelvis), as the velocity reward measures it"),
    ("push_force", 3, "the push force acting on the pelvis now, world frame / 100 N"),
    ("foot_forces", 6, "3-D floor force on the left and right foot, world frame / m g"),
)
PRIVILEGED_SIZE = sum(n for _, n, _ in PRIVILEGED)


class RslRlVecEnv(VecEnv):
    """N Rh1Walk-v1 robots as an rsl_rl ``VecEnv`` (module doc)."""

    def __init__(
        self,
        num_envs: int,
        seed: int = 0,
        max_episode_length: int = MAX_EPISODE_STEPS_V1,
        device: str = "cpu",
        **env_kwargs: Any,
    ) -> None:
        if max_episode_length < 1:
            raise ValueError(f"max_episode_length must be ≥ 1 step, got {max_episode_length}")
        self.venv = Rh1WalkV1VectorEnv(num_envs, max_episode_steps=None, autoreset_mode="SameStep", **env_kwargs)
        self.core = self.venv.core
        self.core.footsteps_in_info = False  # the recorder's footholds: not needed for learning
        self.num_envs = int(num_envs)
        self.num_actions = int(self.venv.single_action_space.shape[0])
        self.max_episode_length = int(max_episode_length)
        self.device = device
        self.cfg = {"env": {k: (list(v) if isinstance(v, tuple) else v) for k, v in env_kwargs.items()}, "seed": seed}
        self.episode_length_buf = torch.zeros(self.num_envs, dtype=torch.long, device=device)
        self._mg = float(self.core.mg)
        obs, _ = self.venv.reset(seed=seed)
        self._obs = self._group(obs)

    # -- observations ----------------------------------------------------------------------------------
    def _privileged(self, velocity: np.ndarray) -> np.ndarray:
        sim = self.core.sim
        live = (sim.push_time > 0.0)[:, None]
        push = np.where(live, sim.push_wrench[:, 0, :3], 0.0) / 100.0
        feet = sim.measurements[:, MEAS_FEET : MEAS_FEET + 6] / self._mg
        return np.concatenate([velocity, push, feet], axis=1)

    def _group(self, obs: np.ndarray, velocity: np.ndarray | None = None) -> TensorDict:
        """The observation groups; ``velocity``: the step's measured COG velocity (``info["velocity"]``; a
        reset robot's is 0)."""
        vel = np.zeros((self.num_envs, 3)) if velocity is None else velocity
        policy = torch.from_numpy(np.ascontiguousarray(obs, dtype=np.float32))
        critic = torch.cat([policy, torch.from_numpy(self._privileged(vel).astype(np.float32))], dim=1)
        return TensorDict({"policy": policy, "critic": critic}, batch_size=[self.num_envs], device=self.device)

    def get_observations(self) -> TensorDict:
        return self._obs

    # -- stepping ----------------------------------------------------------------------------------------
    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        a = actions.detach().to("cpu", torch.float64).numpy()
        obs, reward, terminated, _, info = self.venv.step(a)
        self.episode_length_buf += 1
        timeout = (self.episode_length_buf.numpy() >= self.max_episode_length) & ~terminated
        log = {f"/reward/{t}": torch.from_numpy(info[f"reward_{t}"].astype(np.float32)) for t in REWARD_TERMS_V1}
        final = None
        if terminated.any() or timeout.any():
            final = obs.copy()
            if "final_obs" in info:
                final[terminated] = info["final_obs"][terminated]
            if timeout.any():
                obs_t, _ = self.venv.reset(options={"reset_mask": timeout})
                obs[timeout] = obs_t[timeout]
            ended = terminated | timeout
            log["/episode/fell"] = torch.from_numpy(terminated[ended].astype(np.float32))
        done = terminated | timeout
        self.episode_length_buf[torch.from_numpy(done)] = 0
        vel = np.asarray(info["velocity"], dtype=float)
        self._obs = self._group(obs, np.where(done[:, None], 0.0, vel))
        extras: dict[str, Any] = {"time_outs": torch.from_numpy(timeout), "log": log}
        if final is not None:
            extras["final_obs"] = self._group(final, vel)
        return (
            self._obs,
            torch.from_numpy(reward.astype(np.float32)),
            torch.from_numpy(done),
            extras,
        )

    def close(self) -> None:
        self.venv.close()


class ConcatVecEnv(VecEnv):
    """Several :class:`RslRlVecEnv` as one rsl_rl ``VecEnv``, robots in order: a mixed batch, e.g. most robots
    on our simulator and some on MuJoCo (``envs[k].core.sim``), trained by one policy (``docs/sim2sim.md``).

    Each part steps its own robots with its own slice of the actions; observations, rewards, dones,
    ``time_outs`` and ``final_obs`` are the parts' in order, ``extras["log"]`` the per-robot reward terms of
    every robot and ``/episode/fell`` of every ended episode. ``episode_length_buf`` reads as the parts'
    counters in order and, set (the runner's ``init_at_random_ep_len``), sets each part's slice. The parts
    must share the action size, episode length and device. :func:`make_mixed` seeds them so that robot i
    has the seed it would have at index i of one batch."""

    def __init__(self, envs: list[RslRlVecEnv]) -> None:
        if not envs:
            raise ValueError("ConcatVecEnv needs at least one env")
        first = envs[0]
        for k, e in enumerate(envs[1:], 1):
            for attr in ("num_actions", "max_episode_length", "device"):
                if getattr(e, attr) != getattr(first, attr):
                    raise ValueError(
                        f"envs[{k}].{attr} is {getattr(e, attr)!r}, envs[0].{attr} is {getattr(first, attr)!r}: "
                        "the parts of a ConcatVecEnv must agree"
                    )
        self.envs = list(envs)
        self.num_envs = sum(e.num_envs for e in envs)
        self.num_actions = first.num_actions
        self.max_episode_length = first.max_episode_length
        self.device = first.device
        self.cfg = {"parts": [e.cfg for e in envs], "seed": first.cfg["seed"]}
        bounds = np.cumsum([0] + [e.num_envs for e in envs]).tolist()
        self._slices = [slice(a, b) for a, b in itertools.pairwise(bounds)]

    @property
    def episode_length_buf(self) -> torch.Tensor:  # type: ignore[override]
        return torch.cat([e.episode_length_buf for e in self.envs])

    @episode_length_buf.setter
    def episode_length_buf(self, value: torch.Tensor) -> None:
        if value.shape != (self.num_envs,):
            raise ValueError(f"episode_length_buf must have shape ({self.num_envs},), got {tuple(value.shape)}")
        for e, sl in zip(self.envs, self._slices, strict=True):
            e.episode_length_buf = value[sl].clone()

    def get_observations(self) -> TensorDict:
        return torch.cat([e.get_observations() for e in self.envs])

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        outs = [e.step(actions[sl]) for e, sl in zip(self.envs, self._slices, strict=True)]
        obs = torch.cat([o[0] for o in outs])
        extras: dict[str, Any] = {"time_outs": torch.cat([o[3]["time_outs"] for o in outs])}
        if any("final_obs" in o[3] for o in outs):  # a part without ended robots: its observation stands in
            extras["final_obs"] = torch.cat([o[3].get("final_obs", o[0]) for o in outs])
        log: dict[str, torch.Tensor] = {}
        for o in outs:
            for k, v in o[3]["log"].items():
                log[k] = torch.cat([log[k], v]) if k in log else v
        extras["log"] = log
        return obs, torch.cat([o[1] for o in outs]), torch.cat([o[2] for o in outs]), extras

    def close(self) -> None:
        for e in self.envs:
            e.close()


def make_mixed(
    num_envs: int,
    mujoco_envs: int,
    seed: int = 0,
    max_episode_length: int = MAX_EPISODE_STEPS_V1,
    **env_kwargs: Any,
) -> VecEnv:
    """``num_envs`` robots, the last ``mujoco_envs`` of them simulated by MuJoCo and the others by ours, as
    one rsl_rl ``VecEnv`` (:class:`ConcatVecEnv`; an :class:`RslRlVecEnv` when one simulator has them all).
    ``env_kwargs`` go to both parts and must not name a ``backend``."""
    n, k = int(num_envs), int(mujoco_envs)
    parallel = bool(env_kwargs.pop("parallel", True))
    if "backend" in env_kwargs:
        raise ValueError("make_mixed: the backend of each robot is set by mujoco_envs; do not pass backend")
    if not 0 <= k <= n:
        raise ValueError(f"mujoco_envs must be in [0, num_envs = {n}], got {mujoco_envs!r}")
    groups = [{"robots": n - k, "backend": "ours"}, {"robots": k, "backend": "mujoco"}]
    return make_groups([g for g in groups if g["robots"]], seed, max_episode_length, parallel=parallel, **env_kwargs)


def _merged(base: dict, over: dict) -> dict:
    """``base`` with ``over``'s fields on top, section by section (a nested mapping merges, a value replaces)."""
    out = dict(base)
    for k, v in over.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _sim_root(base: Any) -> dict:
    """The env's ``sim_config`` as a dict: itself, or the YAML it names (None: ``configs/sim.yaml``)."""
    from dynamics.contact import SIM_YAML, load_yaml

    return base if isinstance(base, dict) else load_yaml(SIM_YAML if base is None else base)


def _group_sim(root: dict, sim: Any, where: str) -> dict:
    """``sim`` merged over ``root`` and checked by :meth:`dynamics.SimConfig.load` (errors name ``where``)."""
    from dynamics.contact import ConfigError
    from dynamics.simulator import SimConfig

    if sim is not None and not isinstance(sim, dict):
        raise ValueError(f"{where} must be a mapping of configs/sim.yaml sections or null, got {sim!r}")
    merged = _merged(root, sim or {})
    try:
        SimConfig.load(merged)
    except (ConfigError, ValueError) as e:
        raise ValueError(f"{where}: {e}") from e
    return merged


def group_sim_config(base: Any, sim: dict | None, where: str = "sim") -> dict:
    """The simulator settings of one group of :func:`make_groups`: ``sim`` (``configs/sim.yaml``'s sections,
    only the fields that change: ``{floor: {stiffness: 5.0e+4}, simulation: {dt: 5.0e-4}}``) over ``base``
    (the env's ``sim_config``: a path, a dict or None for ``configs/sim.yaml``), checked by
    :meth:`dynamics.SimConfig.load`; a wrong field raises an error that names ``where``."""
    return _group_sim(_sim_root(base), sim, where)


def _resolve_groups(groups: Any, base: Any, num_envs: int | None, where: str) -> list[tuple[dict, Any]]:
    """Each group checked, with defaults filled in, beside its simulator settings: the merged dict, or ``base``
    itself for a group that changes nothing (:func:`check_groups` documents the checks)."""
    if not isinstance(groups, (list, tuple)) or not groups:
        raise ValueError(f"{where} must be a non-empty list of mappings (robots, backend, sim), got {groups!r}")
    root = None  # base as a dict, read once when a group changes something
    out = []
    for g, group in enumerate(groups):
        at = f"{where}[{g}]"
        if not isinstance(group, dict):
            raise ValueError(f"{at} must be a mapping with robots, backend and sim, got {group!r}")
        unknown = set(group) - {"robots", "backend", "sim"}
        if unknown:
            raise ValueError(f"{at}: unknown field(s) {sorted(unknown)}; known: backend, robots, sim")
        n = group.get("robots")
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise ValueError(f"{at}.robots must be a positive integer, got {n!r}")
        backend = group.get("backend", "ours")
        if backend not in ("ours", "mujoco"):
            raise ValueError(f"{at}.backend must be 'ours' or 'mujoco', got {backend!r}")
        sim = group.get("sim") or {}
        if root is None:
            root = _sim_root(base)
        merged = _group_sim(root, sim, f"{at}.sim")
        out.append(({"robots": n, "backend": backend, "sim": sim}, merged if sim else base))
    total = sum(grp["robots"] for grp, _ in out)
    if num_envs is not None and total != num_envs:
        raise ValueError(f"{where}: the groups' robots add up to {total}, but the batch has {num_envs} (n_envs)")
    return out


def check_groups(groups: Any, base: Any = None, num_envs: int | None = None, where: str = "groups") -> list[dict]:
    """:func:`make_groups`' ``groups``, checked (a wrong field raises an error that names it, with the group's
    index), defaults filled in (``backend: ours``, ``sim: {}``); ``num_envs``, when given, must be the sum of
    the groups' robots. ``base`` is the env's ``sim_config`` that each group's ``sim`` is merged over."""
    return [grp for grp, _ in _resolve_groups(groups, base, num_envs, where)]


def make_groups(
    groups: list[dict],
    seed: int = 0,
    max_episode_length: int = MAX_EPISODE_STEPS_V1,
    **env_kwargs: Any,
) -> VecEnv:
    """A batch made of groups of robots, each group with its own simulator and simulator settings, as one
    rsl_rl ``VecEnv`` (:class:`ConcatVecEnv`, robots in group order): domain randomisation of the contact
    (floor stiffness, damping, friction, the tangential spring, the joint stops, the time step), fixed per
    robot for the run as legged_gym draws its friction per env at creation, and mixed batches.

    Each group is ``{"robots": n, "backend": "ours" | "mujoco" (default ours), "sim": {...}}``, ``sim`` the
    ``configs/sim.yaml`` fields that change (:func:`group_sim_config`, merged over ``env_kwargs``'
    ``sim_config``; :func:`check_groups`). Robot i has the seed it would have at index i of one batch;
    ``env_kwargs`` go to every group and must not name a ``backend``."""
    parallel = bool(env_kwargs.pop("parallel", True))
    if "backend" in env_kwargs:
        raise ValueError("make_groups: each group names its backend; do not pass backend")
    base = env_kwargs.pop("sim_config", None)
    parts, offset = [], 0
    for group, sim_config in _resolve_groups(groups, base, None, "groups"):
        n = group["robots"]
        parts.append(
            RslRlVecEnv(
                n,
                seed=seed + offset,
                max_episode_length=max_episode_length,
                backend=group["backend"],
                sim_config=sim_config,
                parallel=parallel and n > 1,
                **env_kwargs,
            )
        )
        offset += n
    return parts[0] if len(parts) == 1 else ConcatVecEnv(parts)


__all__ = [
    "PRIVILEGED",
    "PRIVILEGED_SIZE",
    "ConcatVecEnv",
    "RslRlVecEnv",
    "check_groups",
    "group_sim_config",
    "make_groups",
    "make_mixed",
]
