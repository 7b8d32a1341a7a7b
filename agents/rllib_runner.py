"""An RLlib env runner that samples the native batched env as arrays (``NativeEnvRunner``).

RLlib's ``SingleAgentEnvRunner`` handles every robot in Python at every step: it unbatches the
observations and actions, appends them to one ``SingleAgentEpisode`` per robot
(``add_env_step``), runs the env-to-module and module-to-env connector pipelines and the per-robot
episode callbacks. On one core that adds 39 µs to the 61 µs of a robot-step of Rh1Walk-v1 (this runner
adds 5; ``docs/scaling.md``). This runner is the same runner (RLlib's own ``env_runner_cls`` extension point:
weights, states, metrics, checkpoints and the learner side are RLlib's), with ``_sample`` rewritten
for the case RLlib's PPO uses, ``truncate_episodes`` fragments:

- each control step is one batched forward pass of the module (``forward_exploration`` or
  ``forward_inference``), the action distribution of the module (``get_exploration_action_dist_cls``),
  a sample and its log-probability (what RLlib's ``GetActions`` connector does), and one call of the
  native env; everything goes into (T, N, ·) arrays;
- the env resets robots in the same step (``autoreset_mode="SameStep"``, the last observation of an
  ended episode in ``info["final_obs"]``), so no step is spent on a reset (RLlib's runner spends one
  per ended episode);
- after the fragment, each robot's rows are cut at its episode ends into ``SingleAgentEpisode`` chunks
  built from numpy arrays (already "numpy'ized", as RLlib's runner returns them), with RLlib's episode
  ids carried over from one fragment to the next, so that RLlib's episode metrics (``get_metrics``),
  its learner connectors and GAE see what the stock runner would give them.

What it does not do, and says so: user connector pipelines (``env_to_module_connector``,
``module_to_env_connector``: a ``ValueError`` names them), stateful modules, ``random_actions`` and
``num_episodes`` sampling (evaluation by episodes), and the ``on_episode_created / start / step``
callbacks; ``on_episode_end`` and ``on_sample_end`` are called. The env must be
:func:`agents.train_rllib.make_vector_env`'s (``LeanInfo`` over the native vector env).
"""

from __future__ import annotations

import time
import uuid
from typing import Any

import numpy as np
import torch
from ray.rllib.callbacks.utils import make_callback
from ray.rllib.core.columns import Columns
from ray.rllib.env.single_agent_env_runner import SingleAgentEnvRunner
from ray.rllib.env.single_agent_episode import SingleAgentEpisode
from ray.rllib.utils.metrics import WEIGHTS_SEQ_NO


class NativeEnvRunner(SingleAgentEnvRunner):
    """``SingleAgentEnvRunner`` with an array sampler for the native batched env (module doc)."""

    def __init__(self, *, config: Any, **kwargs: Any) -> None:
        for field in ("env_to_module_connector", "module_to_env_connector"):
            if getattr(config, field, None) is not None:
                raise ValueError(
                    f"{field}: NativeEnvRunner samples without connector pipelines (agents/rllib_runner.py); "
                    "unset it or use RLlib's SingleAgentEnvRunner"
                )
        super().__init__(config=config, **kwargs)
        self._native = None
        if self.env is not None:
            env = self.env
            while not hasattr(env, "seed_offset"):  # DictInfoToList(... LeanInfo(native)): the LeanInfo layer
                if not hasattr(env, "env"):
                    raise ValueError("NativeEnvRunner needs agents.train_rllib.make_vector_env's env (LeanInfo)")
                env = env.env
            self._native = env
        self._obs: np.ndarray | None = None  # the observation to act on, (N, obs_dim)
        self._ids: list[str] = []  # RLlib episode id per robot
        self._t: np.ndarray = np.zeros(0, dtype=np.int64)  # steps of each robot's ongoing episode so far
        self._t_start: np.ndarray = np.zeros(0)  # perf_counter at each ongoing episode's start

    def _reset_native(self) -> None:
        obs, _ = self._native.reset(seed=self._seed if self._needs_initial_reset else None)
        n = self.num_envs
        self._obs = np.asarray(obs, dtype=np.float32)
        self._ids = [uuid.uuid4().hex for _ in range(n)]
        self._t = np.zeros(n, dtype=np.int64)
        self._t_start = np.full(n, time.perf_counter())
        self._ongoing_episodes_for_metrics.clear()
        self._needs_initial_reset = False

    def _sample(
        self,
        *,
        num_timesteps: int | None = None,
        num_episodes: int | None = None,
        explore: bool,
        random_actions: bool = False,
        force_reset: bool = False,
    ) -> list[SingleAgentEpisode]:
        """``num_timesteps`` robot-steps (rounded up to whole control steps of all robots) as episode chunks."""
        if num_timesteps is None or num_episodes is not None or random_actions:
            raise ValueError(
                "NativeEnvRunner samples truncate_episodes fragments only (num_timesteps; no num_episodes, "
                "no random_actions)"
            )
        if self._native is None:
            raise ValueError(f"{self} has no env to sample")
        if force_reset or self._needs_initial_reset or self._obs is None:
            self._reset_native()
        n = self.num_envs
        steps = max(1, -(-int(num_timesteps) // n))
        module = self.module
        dist_cls = module.get_exploration_action_dist_cls() if explore else module.get_inference_action_dist_cls()
        obs_dim = self._obs.shape[1]
        obs = np.empty((steps + 1, n, obs_dim), dtype=np.float32)
        obs[0] = self._obs
        actions = rewards = logp = dist_in = None
        terminated = np.zeros((steps, n), dtype=bool)
        truncated = np.zeros((steps, n), dtype=bool)
        finals: dict[int, np.ndarray] = {}
        for t in range(steps):
            with torch.no_grad():
                batch = {Columns.OBS: torch.from_numpy(obs[t])}
                out = module.forward_exploration(batch) if explore else module.forward_inference(batch)
                inputs = out[Columns.ACTION_DIST_INPUTS]
                dist = dist_cls.from_logits(inputs)
                if not explore:
                    dist = dist.to_deterministic()
                act = dist.sample()
                lp = dist.logp(act)
            if actions is None:
                actions = np.empty((steps, *act.shape), dtype=np.float32)
                logp = np.empty((steps, *lp.shape), dtype=np.float32)
                dist_in = np.empty((steps, *inputs.shape), dtype=np.float32)
                rewards = np.empty((steps, n), dtype=np.float32)
            actions[t] = act.numpy()
            logp[t] = lp.numpy()
            dist_in[t] = inputs.numpy()
            o, r, te, tr, info = self._native.step(actions[t])
            obs[t + 1] = o
            rewards[t] = r
            terminated[t] = te
            truncated[t] = tr
            if "final_obs" in info:
                finals[t] = np.asarray(info["final_obs"], dtype=np.float32)
        self._obs = obs[steps].copy()
        return self._episodes(steps, obs, actions, rewards, logp, dist_in, terminated, truncated, finals)

    def _episodes(self, steps, obs, actions, rewards, logp, dist_in, terminated, truncated, finals):
        """Cut each robot's rows at its episode ends into ``SingleAgentEpisode`` chunks (module doc)."""
        now = time.perf_counter()
        done = terminated | truncated
        obs_space, act_space = self.env.single_observation_space, self.env.single_action_space
        seq = self._weights_seq_no
        ended: list[SingleAgentEpisode] = []
        ongoing: list[SingleAgentEpisode] = []

        def chunk(j: int, a: int, b: int, last_obs: np.ndarray, term: bool, trunc: bool) -> SingleAgentEpisode:
            length = b - a
            ep = SingleAgentEpisode(
                self._ids[j],
                observations=np.concatenate([obs[a:b, j], last_obs[None]], axis=0),
                observation_space=obs_space,
                infos=[{} for _ in range(length + 1)],
                actions=np.ascontiguousarray(actions[a:b, j]),
                action_space=act_space,
                rewards=np.ascontiguousarray(rewards[a:b, j]),
                terminated=term,
                truncated=trunc,
                extra_model_outputs={
                    Columns.ACTION_DIST_INPUTS: np.ascontiguousarray(dist_in[a:b, j]),
                    Columns.ACTION_LOGP: np.ascontiguousarray(logp[a:b, j]),
                    WEIGHTS_SEQ_NO: np.full(length, seq, dtype=np.int64),
                },
                t_started=int(self._t[j]),
                len_lookback_buffer=0,
            )
            ep._start_time, ep._last_step_time = float(self._t_start[j]), now
            return ep

        for j in range(self.num_envs):
            a = 0
            for t in np.flatnonzero(done[:, j]):
                t = int(t)
                term = bool(terminated[t, j])
                ep = chunk(j, a, t + 1, finals[t][j], term, not term)
                ended.append(ep)
                prev = self._ongoing_episodes_for_metrics[ep.id_]
                make_callback(
                    "on_episode_end",
                    callbacks_objects=self._callbacks,
                    callbacks_functions=self.config.callbacks_on_episode_end,
                    kwargs=dict(
                        episode=ep,
                        prev_episode_chunks=prev,
                        env_runner=self,
                        metrics_logger=self.metrics,
                        env=self.env.unwrapped,
                        rl_module=self.module,
                        env_index=j,
                    ),
                )
                self._ids[j] = uuid.uuid4().hex
                self._t[j] = 0
                self._t_start[j] = now
                a = t + 1
            if a < steps:
                ep = chunk(j, a, steps, obs[steps, j], False, False)
                self._ongoing_episodes_for_metrics[ep.id_].append(ep)
                ongoing.append(ep)
                self._t[j] += steps - a
        ts = steps * self.num_envs
        self._done_episodes_for_metrics.extend(ended)
        self._log_env_steps(metric=self._metrics_num_env_steps_sampled, num_steps=ts)
        self._increase_sampled_metrics(ts, len(ended))
        return ended + ongoing
