"""The native batched Rh1Walk-v0: N robots stepped in one compiled call, and an SB3 adapter.

``gymnasium.make_vec("Rh1Walk-v0", num_envs=N, vectorization_mode="vector_entry_point")`` makes a
:class:`Rh1WalkVectorEnv`. It follows Gymnasium 1.x's vector API: batched spaces, infos as dicts
of arrays with ``_key`` masks, and autoreset in ``NextStep`` mode by default (a sub-env that ended
is reset by the following ``step``, which returns its first observation with reward 0 and
terminated = truncated = False), or ``SameStep`` (the reset happens in the same step; the last
observation is in ``info["final_obs"]``). Sub-env i of ``reset(seed=s)`` is seeded with s + i,
as ``SyncVectorEnv`` does, so it gives the numbers of ``gymnasium.make("Rh1Walk-v0")`` reset with
seed s + i, bit for bit.

:class:`SB3VecEnv` adapts it to stable-baselines3's ``VecEnv`` (``terminal_observation``,
``TimeLimit.truncated``); ``SB3VecEnv(n, version="v1")`` adapts ``Rh1Walk-v1`` the same way.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import MAX_EPISODE_STEPS
from .core import OBS_SIZE, EnvConfig, WalkCore, observation_structure
from .walk_env import check_action


class Rh1WalkVectorEnv(VectorEnv):
    """N Rh1Walk-v0 robots in one :class:`dynamics.BatchSimulator` (module doc)."""

    core_class: Any = WalkCore
    obs_size: int = OBS_SIZE
    structure = staticmethod(observation_structure)
    reset_option = "gait"  # the per-robot reset option: options["gait"] (v0), options["command"] (v1)

    def __init__(
        self,
        num_envs: int = 1,
        config: str | Path | dict | None = None,
        max_episode_steps: int | None = MAX_EPISODE_STEPS,
        autoreset_mode: str | AutoresetMode = "NextStep",
        parallel: bool = True,
        render_mode: str | None = None,
        **kwargs: Any,
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode must be None, got {render_mode!r}")
        self.num_envs = int(num_envs)
        if self.num_envs < 1:
            raise ValueError(f"num_envs must be ≥ 1, got {num_envs}")
        mode = AutoresetMode(autoreset_mode) if isinstance(autoreset_mode, str) else autoreset_mode
        if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
            raise ValueError(f"autoreset_mode must be NextStep or SameStep, got {autoreset_mode!r}")
        self.metadata = {"autoreset_mode": mode, "render_modes": []}
        self.render_mode = None
        self.config = EnvConfig.from_yaml_and_kwargs(config, **kwargs)
        self.core = self.core_class(self.num_envs, self.config, parallel=parallel)
        self.max_episode_steps = None if max_episode_steps is None else int(max_episode_steps)
        self.single_action_space = spaces.Box(-1.0, 1.0, (self.core.n_action,), dtype=np.float32)
        self.single_observation_space = spaces.Box(-np.inf, np.inf, (self.obs_size,), dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.observation_structure = self.structure()
        self._rngs: list[np.random.Generator] = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._steps = np.zeros(self.num_envs, dtype=np.int64)
        self._ready = False

    @property
    def dt(self) -> float:
        return self.core.control_dt

    def _reset_one(self, i: int, gait: Any = None) -> None:
        self.core.reset_robot(i, self._rngs[i], gait)
        self._steps[i] = 0
        self._autoreset[i] = False

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict | None = None):
        options = {} if options is None else options
        mask = options.get("reset_mask")
        mask = np.ones(self.num_envs, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        if mask.shape != (self.num_envs,):
            raise ValueError(f"options['reset_mask'] must have shape ({self.num_envs},), got {mask.shape}")
        if seed is not None:
            seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, int) else list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed must be an int or a list of {self.num_envs} seeds, got {len(seeds)}")
            for i, s in enumerate(seeds):
                if mask[i]:
                    self._rngs[i] = seeding.np_random(s)[0]
        per = options.get(self.reset_option)
        if isinstance(per, np.ndarray) and per.ndim == 2:
            per = list(per)
        for i in np.flatnonzero(mask):
            item = per[i] if isinstance(per, (list, tuple)) and not _is_vector(per) else per
            self._reset_one(int(i), item)
        self._ready = True
        obs = self.core.evaluate()[0]
        return obs.astype(np.float32), {}

    def step(self, actions):
        if not self._ready:
            raise RuntimeError("call reset() before step()")
        a = check_action(actions, self.action_space.shape)
        mode = self.metadata["autoreset_mode"]
        restart = self._autoreset.copy() if mode == AutoresetMode.NEXT_STEP else np.zeros(self.num_envs, dtype=bool)
        diverged = self.core.apply(a)
        for i in np.flatnonzero(restart):
            self._reset_one(int(i))
        obs, reward, terminated, truncated, info = self.core.evaluate(diverged & ~restart)
        self._steps += ~restart
        if self.max_episode_steps is not None:
            truncated |= (self._steps >= self.max_episode_steps) & ~terminated
        reward[restart] = 0.0
        terminated[restart] = False
        truncated[restart] = False
        done = terminated | truncated
        infos = {k: np.asarray(v) for k, v in info.items()}
        infos = {**infos, **{f"_{k}": ~restart for k in infos}}
        obs = obs.astype(np.float32)
        if mode == AutoresetMode.SAME_STEP and done.any():
            infos["final_obs"] = np.where(done[:, None], obs, 0.0).astype(np.float32)
            infos["_final_obs"] = done.copy()
            for i in np.flatnonzero(done):
                self._reset_one(int(i))
            fresh = self.core.evaluate()[0]
            obs[done] = fresh[done].astype(np.float32)
        else:
            self._autoreset = done
        return obs, reward, terminated, truncated, infos


def _is_vector(x: Any) -> bool:
    """A flat list of numbers (one command for every robot) rather than one entry per robot."""
    return isinstance(x, (list, tuple)) and len(x) > 0 and all(isinstance(v, (int, float)) for v in x)


class SB3VecEnv:
    """stable-baselines3 ``VecEnv`` over :class:`Rh1WalkVectorEnv` (same-step autoreset).

    ``infos[i]["terminal_observation"]`` holds the last observation of an episode that ended and
    ``infos[i]["TimeLimit.truncated"]`` says it was cut by the time limit, as SB3 expects.
    """

    def __new__(cls, *args: Any, **kwargs: Any):
        from stable_baselines3.common.vec_env.base_vec_env import VecEnv

        class _Adapter(VecEnv):
            def __init__(self, num_envs: int = 1, version: str = "v0", **env_kwargs: Any) -> None:
                env_kwargs.setdefault("autoreset_mode", "SameStep")
                if version == "v1":
                    from .command_env import Rh1WalkV1VectorEnv

                    self.venv = Rh1WalkV1VectorEnv(num_envs, **env_kwargs)
                elif version == "v0":
                    self.venv = Rh1WalkVectorEnv(num_envs, **env_kwargs)
                else:
                    raise ValueError(f"version must be 'v0' or 'v1', got {version!r}")
                super().__init__(num_envs, self.venv.single_observation_space, self.venv.single_action_space)
                self._actions = None
                self._seed: int | None = None

            def seed(self, seed: int | None = None):
                self._seed = seed
                return [None if seed is None else seed + i for i in range(self.num_envs)]

            def reset(self):
                seed, self._seed = self._seed, None
                obs, _ = self.venv.reset(seed=seed)
                return obs

            def step_async(self, actions) -> None:
                self._actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)

            def step_wait(self):
                obs, reward, terminated, truncated, info = self.venv.step(self._actions)
                done = terminated | truncated
                infos = []
                for i in range(self.num_envs):
                    d = {k: v[i] for k, v in info.items() if not k.startswith("_") and k != "final_obs"}
                    if done[i]:
                        d["terminal_observation"] = info["final_obs"][i]
                        d["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                    infos.append(d)
                return obs, reward.astype(np.float32), done, infos

            def close(self) -> None:
                self.venv.close()

            def get_attr(self, attr_name, indices=None):
                return [getattr(self.venv, attr_name) for _ in self._get_indices(indices)]

            def set_attr(self, attr_name, value, indices=None) -> None:
                setattr(self.venv, attr_name, value)

            def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
                fn = getattr(self.venv, method_name)
                if method_name == "set_command":  # per robot: the adapter's indices are the robots
                    idx = list(self._get_indices(indices))
                    fn(*method_args, robots=idx, **method_kwargs)
                    return [None for _ in idx]
                return [fn(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

            def set_command(self, command, indices=None, hold: bool = True) -> None:
                """(vx, vy, ωz) for every robot or for ``indices`` (Rh1Walk-v1)."""
                idx = None if indices is None else list(self._get_indices(indices))
                self.venv.set_command(command, robots=idx, hold=hold)

            def env_is_wrapped(self, wrapper_class, indices=None):
                return [False for _ in self._get_indices(indices)]

        return _Adapter(*args, **kwargs)
