"""Gymnasium environments for learned humanoid walking on the Rh-1 robot.

Importing ``rh1_env`` registers ``Rh1Walk-v0`` (one precomputed gait per episode) and ``Rh1Walk-v1``
(velocity commands on references made online), each as a single env and a native vector env::

    import gymnasium as gym
    import rh1_env  # noqa: F401

    env = gym.make("Rh1Walk-v0")
    envs = gym.make_vec("Rh1Walk-v0", num_envs=64, vectorization_mode="vector_entry_point")
    env = gym.make("Rh1Walk-v1"); env.unwrapped.set_command([0.19, 0.0, 0.0])
"""

from __future__ import annotations

import os

from gymnasium.envs.registration import register, registry

# numba's error-message highlighting off before numba is first imported (a submodule of this
# package may import it before ``dynamics``): the reason is in ``dynamics.firstrun``.
os.environ.setdefault("NUMBA_DISABLE_ERROR_MESSAGE_HIGHLIGHTING", "1")

MAX_EPISODE_STEPS = 1500  # 30 s at 50 Hz: longer than the longest default gait

if "Rh1Walk-v0" not in registry:
    register(
        id="Rh1Walk-v0",
        entry_point="rh1_env.walk_env:Rh1WalkEnv",
        vector_entry_point="rh1_env.vector_env:Rh1WalkVectorEnv",
        max_episode_steps=MAX_EPISODE_STEPS,
    )

if "Rh1Walk-v1" not in registry:
    register(
        id="Rh1Walk-v1",
        entry_point="rh1_env.command_env:Rh1WalkV1Env",
        vector_entry_point="rh1_env.command_env:Rh1WalkV1VectorEnv",
        max_episode_steps=1000,  # 20 s at 50 Hz
    )


def __getattr__(name: str):
    if name == "Rh1WalkEnv":
        from .walk_env import Rh1WalkEnv

        return Rh1WalkEnv
    if name == "Rh1WalkVectorEnv":
        from .vector_env import Rh1WalkVectorEnv

        return Rh1WalkVectorEnv
    if name in ("EnvConfig", "EnvConfigError"):
        from . import core

        return getattr(core, name)
    raise AttributeError(name)


__all__ = ["MAX_EPISODE_STEPS", "EnvConfig", "EnvConfigError", "Rh1WalkEnv", "Rh1WalkVectorEnv"]
