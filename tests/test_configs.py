"""Every run config the project ships passes its trainer's checks.

The configs in ``configs/ppo``, ``configs/rsl_rl`` and ``configs/rllib``, and the run configs beside the shipped
policies in ``agents/pretrained`` (what ``rh1 eval`` and ``rh1 view`` rebuild a policy's env from), are read by
the trainers' own ``load_config``, which refuses an unknown field, a wrong type or a bad value, naming it, and
builds each ``env:`` section's ``EnvConfig``. Without this test a misspelled field in a shipped YAML would
surface only when a user runs it.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from agents import train_ppo, train_rllib, train_rsl
from agents.policies import policy_env_kwargs

REPO = Path(__file__).resolve().parents[1]
LOADERS = {"ppo": train_ppo.load_config, "rsl_rl": train_rsl.load_config, "rllib": train_rllib.load_config}
RUN_CONFIGS = [(kind, p) for kind in LOADERS for p in sorted((REPO / "configs" / kind).glob("*.yaml"))]
PRETRAINED = sorted((REPO / "agents" / "pretrained").glob("*.yaml"))
# a shipped policy's kind is its file's suffix, as rh1 eval reads it: an rsl_rl .pt or an SB3 .zip (v0)
POLICY_LOADERS = {".pt": train_rsl.load_config, ".zip": train_ppo.load_config}


def test_there_are_configs_to_check():
    """The globs find the configs (at least the nine policies left after the 2026-12-22 retirement,
    docs/baselines.md), and every shipped policy file has its run config beside it, so each is checked below."""
    policies = sorted(p for s in POLICY_LOADERS for p in (REPO / "agents" / "pretrained").glob(f"*{s}"))
    assert len(RUN_CONFIGS) >= 20 and len(PRETRAINED) >= 9, (len(RUN_CONFIGS), len(PRETRAINED))
    assert sorted(p.with_suffix(".yaml") for p in policies) == PRETRAINED
    assert {kind for kind, _ in RUN_CONFIGS} == set(LOADERS)


@pytest.mark.parametrize("kind,path", RUN_CONFIGS, ids=[f"{k}/{p.name}" for k, p in RUN_CONFIGS])
def test_shipped_run_config_loads(kind, path):
    cfg = LOADERS[kind](path)
    assert isinstance(cfg, dict) and cfg


@pytest.mark.parametrize("path", PRETRAINED, ids=[p.name for p in PRETRAINED])
def test_pretrained_run_config_loads(path):
    policies = [path.with_suffix(s) for s in POLICY_LOADERS if path.with_suffix(s).exists()]
    assert policies, f"{path.name}: no policy beside it"
    policy = policies[0]
    if policy.suffix == ".pt":  # the config rh1 eval and rh1 view rebuild the policy's env from
        assert train_rsl.run_config_path(policy) == path
        assert isinstance(policy_env_kwargs(str(policy)), dict)
    cfg = POLICY_LOADERS[policy.suffix](path)
    assert isinstance(cfg, dict) and cfg


@pytest.mark.parametrize("kind", sorted(LOADERS))
def test_a_misspelled_field_is_refused(kind, tmp_path):
    # the check the tests above lean on: a shipped config with one field misspelled is refused, by name
    src = next(p for k, p in RUN_CONFIGS if k == kind)
    cfg = yaml.safe_load(src.read_text())
    cfg["sede"] = cfg.pop("seed", 0)
    bad = tmp_path / src.name
    bad.write_text(yaml.safe_dump(cfg))
    with pytest.raises(ValueError, match="sede"):
        LOADERS[kind](bad)


def test_a_missing_checkpoint_is_named_as_such(tmp_path):
    """A checkpoint path that is not there is reported as a missing checkpoint, not as a missing run config; a
    checkpoint without a config beside it still names the config."""
    with pytest.raises(FileNotFoundError, match=r"nope\.pt: no such checkpoint"):
        train_rsl.run_config_path(tmp_path / "nope.pt")
    (tmp_path / "alone.pt").write_bytes(b"")
    with pytest.raises(FileNotFoundError, match="no run config"):
        train_rsl.run_config_path(tmp_path / "alone.pt")
