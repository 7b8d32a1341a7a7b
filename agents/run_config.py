"""What the three trainers' run configs share: the ``env:`` section, given to the env as keyword arguments and
checked by the env's own ``EnvConfig`` (which names a wrong field)."""

from __future__ import annotations

from pathlib import Path


def env_kwargs(env: dict) -> dict:
    """A run config's ``env:`` section as env keyword arguments: YAML lists as the tuples ``EnvConfig`` takes."""
    return {k: (tuple(v) if isinstance(v, list) else v) for k, v in env.items()}


def check_env(env: dict, where: str | Path) -> None:
    """Build the section's ``EnvConfig``; a bad field raises ``ValueError("<where>: env: …")`` naming it."""
    from rh1_env.core import EnvConfig  # deferred, as the trainers defer the env

    try:
        EnvConfig.from_yaml_and_kwargs(**env_kwargs(env))
    except ValueError as e:
        raise ValueError(f"{where}: env: {e}") from e


__all__ = ["check_env", "env_kwargs"]
