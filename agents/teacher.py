"""The scripted controller as an rsl_rl teacher, for a kick-started residual policy (issue 13, item 2).

A run of ``rh1 train --trainer rsl_rl`` whose YAML has a ``teacher`` section (``configs/rsl_rl/residual_dagger.yaml``)
first trains its actor by DAgger (Ross et al. 2011) with rsl_rl's own ``DistillationRunner``: the actor acts,
and at every state it visits it is taught the action of :class:`agents.scripted.ScriptedPolicy`, the COG–ZMP
stabiliser on the online reference. PPO then starts from that actor (``agents.train_rsl``). The policy that
ships is the network alone: no scripted stabiliser runs beside it when it plays.

:class:`ScriptedTeacher` is the rsl_rl model the ``Distillation`` algorithm calls as ``teacher(obs)`` and
``teacher.reset(dones)``. With the env's ``step_action`` on, it teaches a zero step action (the scripted walk
keeps the generator's steps) or, with ``step_gain`` > 0, capture-point stepping with that gain asked for through
the step action (``CommandCore.capture_point_step_action``). It has no parameters; its state is the
stabiliser's low-pass filtered pelvis shift, one per robot, cleared when a robot's episode ends.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from tensordict import TensorDict


class ScriptedTeacher(torch.nn.Module):
    """``agents.scripted.ScriptedPolicy`` behind rsl_rl's model interface (module doc).

    Built by rsl_rl as ``ScriptedTeacher(obs, obs_groups, "teacher", num_actions, **cfg)``; its observation set
    must be the env's raw ``policy`` group (the 105 numbers of Rh1Walk-v1). ``gains``: ``ScriptedGains`` fields
    that replace ``ScriptedPolicy.default_gains_v1()``'s; ``step_gain``: the capture-point gain of its step action
    (the env's ``step_action`` on; 0: none). :meth:`attach` gives it the env whose robots it
    teaches (rsl_rl's constructor sees only observations)."""

    is_recurrent = False

    def __init__(
        self,
        obs: TensorDict,
        obs_groups: dict[str, list[str]],
        obs_set: str,
        output_dim: int,
        gains: dict[str, float] | None = None,
        step_gain: float = 0.0,
        **unused: Any,
    ) -> None:
        super().__init__()
        if list(obs_groups[obs_set]) != ["policy"]:
            raise ValueError(
                f"ScriptedTeacher reads the raw 'policy' group only, got obs_groups.{obs_set} = {obs_groups[obs_set]}"
            )
        if unused:
            raise ValueError(f"ScriptedTeacher: unknown argument(s) {sorted(unused)}; known: gains, step_gain")
        self.output_dim = int(output_dim)
        self.gains = dict(gains or {})
        self.step_gain = float(step_gain)
        self.policy = None
        self.cores: list[Any] = []

    def attach(self, env: Any) -> None:
        """Teach the robots of ``env`` (an ``RslRlVecEnv`` or a ``ConcatVecEnv`` of them: one config)."""
        from agents.policies import scripted_gains
        from agents.scripted import ScriptedPolicy

        parts = [env] if hasattr(env, "core") else list(env.envs)
        part = parts[0]
        self.cores = [p.core for p in parts]
        gains = scripted_gains(self.gains, ScriptedPolicy.default_gains_v1(), "teacher.gains")
        self.policy = ScriptedPolicy(part, gains)
        n_action = int(part.core.n_action)
        if n_action != self.output_dim:
            raise ValueError(
                f"ScriptedTeacher: the env's actions have {n_action} numbers, the policy's {self.output_dim}"
            )
        self.policy.reset()

    def forward(self, obs: TensorDict, stochastic_output: bool = False) -> torch.Tensor:
        """The stabiliser's action for each robot (deterministic; ``stochastic_output`` is ignored)."""
        if self.policy is None:
            raise RuntimeError("ScriptedTeacher.attach(env) must be called before it acts")
        x = obs["policy"]
        a = self.policy(x.detach().cpu().numpy().astype(np.float64))
        if a.shape[-1] < self.output_dim:  # the env's step action (``step_action``)
            if self.step_gain > 0.0:  # capture-point stepping, asked for through the step action
                step = np.concatenate([c.capture_point_step_action(self.step_gain) for c in self.cores])
            else:  # the scripted walk keeps the generator's steps
                step = np.zeros((*a.shape[:-1], self.output_dim - a.shape[-1]))
            a = np.concatenate([a, step], axis=-1)
        return torch.as_tensor(a, dtype=torch.float32, device=x.device)

    def reset(self, dones: torch.Tensor | None = None, hidden_state: Any = None) -> None:
        """Clear the filter of the robots whose episode ended (all of them with ``dones`` None)."""
        if self.policy is None:
            return
        if dones is None:
            self.policy.reset()
        else:
            rows = np.flatnonzero(dones.detach().cpu().numpy().reshape(-1) > 0)
            if rows.size:
                self.policy.reset(rows)

    def get_hidden_state(self) -> None:
        return None

    def detach_hidden_state(self, dones: torch.Tensor | None = None) -> None:
        return None


__all__ = ["ScriptedTeacher"]
