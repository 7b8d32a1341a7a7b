"""Every run config the project ships passes its trainer's checks and arrives as it is written.

The configs in ``configs/ppo``, ``configs/rsl_rl`` and ``configs/rllib``, and the run configs beside the shipped
policies in ``agents/pretrained`` (what ``rh1 eval`` and ``rh1 view`` rebuild a policy's env from), are read by
the trainers' own ``load_config``, which refuses an unknown field, a wrong type or a bad value, naming it, and
builds each ``env:`` section's ``EnvConfig``. Without this test a misspelled field in a shipped YAML would
surface only when a user runs it.

The oracles are outside the loaders: the YAML text itself (``yaml.safe_load``: every field written arrives with
the value written; the loaders have no include or base mechanism, only defaults for what is not written, and the
``env:`` section is keyword arguments over ``configs/env.yaml``), the URDF (its 21 revolute joints: one action per
joint) and, for a shipped policy, the weights in its checkpoint file (``torch.load``: the actor's input and output
widths and hidden layers), against the env its run config builds.
"""

from __future__ import annotations

import io
import re
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch
import yaml

from agents import run_config, train_ppo, train_rllib, train_rsl
from agents.policies import POLICY_ENV, make_policy, policy_env_kwargs, policy_vector_env
from rh1_env.command_core import action_size
from rh1_env.core import EnvConfig

REPO = Path(__file__).resolve().parents[1]
LOADERS = {"ppo": train_ppo.load_config, "rsl_rl": train_rsl.load_config, "rllib": train_rllib.load_config}
RUN_CONFIGS = [(kind, p) for kind in LOADERS for p in sorted((REPO / "configs" / kind).glob("*.yaml"))]
PRETRAINED = sorted((REPO / "agents" / "pretrained").glob("*.yaml"))
# a shipped policy's kind is its file's suffix, as rh1 eval reads it: an rsl_rl .pt or an SB3 .zip (v0)
POLICY_LOADERS = {".pt": train_rsl.load_config, ".zip": train_ppo.load_config}
# one action per actuated joint: the URDF's revolute joints, counted in the file (not by the model loader)
NJ = sum(j.get("type") == "revolute" for j in ET.parse(REPO / "configs" / "rh1.urdf").getroot().iter("joint"))
BASE_ENV = EnvConfig.from_yaml_and_kwargs()  # configs/env.yaml: what a run's env section is written over


def assert_as_written(written: Any, got: Any, where: str) -> None:
    """``got`` carries everything ``written`` (a YAML value) says: each mapping key with its value (a loader may add
    defaults beside them, never drop or change one), sequences element by element (a list may arrive as a tuple),
    numbers equal (an int may arrive as a float, a bool only as that bool), anything else equal."""
    if isinstance(written, dict):
        assert isinstance(got, dict), f"{where}: written a mapping, got {got!r}"
        for key, val in written.items():
            assert key in got, f"{where}.{key}: written {val!r}, dropped"
            assert_as_written(val, got[key], f"{where}.{key}")
    elif isinstance(written, list):
        assert isinstance(got, (list, tuple)) and len(got) == len(written), f"{where}: written {written}, got {got!r}"
        for i, (w, g) in enumerate(zip(written, got, strict=True)):
            assert_as_written(w, g, f"{where}[{i}]")
    elif isinstance(written, bool) or written is None:
        assert got is written, f"{where}: written {written!r}, got {got!r}"
    elif isinstance(written, (int, float)):
        assert not isinstance(got, bool) and isinstance(got, (int, float, np.number)), f"{where}: got {got!r}"
        assert float(got) == float(written), f"{where}: written {written!r}, got {got!r}"
    else:
        assert got == written, f"{where}: written {written!r}, got {got!r}"


def check_env_section(written: dict) -> EnvConfig:
    """The ``env:`` section's ``EnvConfig`` (as the trainers build it: the section's keyword arguments over
    ``configs/env.yaml``) has each written field at its written value and every other field at configs/env.yaml's."""
    env = EnvConfig.from_yaml_and_kwargs(**run_config.env_kwargs(written))
    for f in fields(EnvConfig):
        if f.name in written:
            assert_as_written(written[f.name], getattr(env, f.name), f"env.{f.name}")
        else:
            assert getattr(env, f.name) == getattr(BASE_ENV, f.name), f"env.{f.name}: not written, yet changed"
    return env


def v0_policy_outputs(cfg_written: dict, env_actions: int) -> int:
    """A Rh1Walk-v0 SB3 policy's output width as its run config documents it (configs/ppo/residual.yaml): the env's
    actions, or with ``base: scripted`` the joint residuals if ``policy_gain`` > 0 plus two pelvis-shift residuals if
    ``shift_gain`` > 0."""
    if cfg_written.get("base", "none") != "scripted":
        return env_actions
    gain, shift = cfg_written.get("policy_gain", 1.0), cfg_written.get("shift_gain", 0.0)
    return (env_actions if gain > 0 else 0) + (2 if shift > 0 else 0)


def check_loaded(kind: str, loader, path: Path) -> tuple[dict, dict, EnvConfig]:
    """Load ``path`` with its trainer's loader; every field written in the file arrives with its written value, and
    the env section builds an ``EnvConfig`` of those values (``check_env_section``)."""
    written = yaml.safe_load(path.read_text())
    cfg = loader(path)
    assert_as_written(written, cfg, path.name)
    env = check_env_section(written.get("env") or {})
    step = float((written.get("env") or {}).get("step_action", 0.0))
    if kind == "ppo":  # Rh1Walk-v0: one action per joint; the policy's width is train_ppo.policy_outputs
        n = train_ppo.policy_outputs(NJ, float(cfg["policy_gain"]), float(cfg["shift_gain"]))
        assert (n if cfg["base"] == "scripted" else NJ) == v0_policy_outputs(written, NJ)
    else:  # Rh1Walk-v1: the joints, then the step offset (x, y) when step_action > 0
        assert action_size(NJ, env.step_action) == NJ + (2 if step > 0 else 0)
    return written, cfg, env


def test_there_are_configs_to_check():
    """The globs find the configs (at least the nine policies left after the 2026-12-22 retirement,
    docs/baselines.md), and every shipped policy file has its run config beside it, so each is checked below."""
    policies = sorted(p for s in POLICY_LOADERS for p in (REPO / "agents" / "pretrained").glob(f"*{s}"))
    assert len(RUN_CONFIGS) >= 20 and len(PRETRAINED) >= 9, (len(RUN_CONFIGS), len(PRETRAINED))
    assert sorted(p.with_suffix(".yaml") for p in policies) == PRETRAINED
    assert {kind for kind, _ in RUN_CONFIGS} == set(LOADERS)
    assert NJ == 21  # the robot the configs' comments speak of (21 joint actions)


@pytest.mark.parametrize("kind,path", RUN_CONFIGS, ids=[f"{k}/{p.name}" for k, p in RUN_CONFIGS])
def test_shipped_run_config_loads(kind, path):
    """The trainer's loader passes the file, keeps every field written in it at its value (against the YAML read
    here), its env section builds the EnvConfig of those values over configs/env.yaml, and the action width it
    implies is the documented one (v1: 21 joints + 2 with step_action; v0: train_ppo.policy_outputs)."""
    check_loaded(kind, LOADERS[kind], path)


def _actor_layers(state: dict, prefix: str) -> list[torch.Tensor]:
    """The weight matrices of the linear layers ``<prefix><i>.weight``, in the order of ``i``."""
    pat = re.compile(rf"^{re.escape(prefix)}(\d+)\.weight$")
    found = sorted((int(m.group(1)), w) for k, w in state.items() if (m := pat.match(k)))
    assert found, f"no {prefix}<i>.weight in {sorted(state)}"
    return [w for _, w in found]


@pytest.mark.parametrize("path", PRETRAINED, ids=[p.name for p in PRETRAINED])
def test_pretrained_run_config_loads(path):
    """A shipped policy's run config loads as written (test_shipped_run_config_loads' checks), and the network in the
    policy file (torch.load of its weights) fits the env that config builds: its input width is that env's
    observation, its output width that env's action (21, or 23 with step_action: a policy shipped beside a config of
    another action size fails here), its hidden layers those the config names; an rsl_rl policy's env settings
    (policy_env_kwargs) are the config's POLICY_ENV fields as written, and rh1 eval's policy acts in that env."""
    policies = [path.with_suffix(s) for s in POLICY_LOADERS if path.with_suffix(s).exists()]
    assert policies, f"{path.name}: no policy beside it"
    policy = policies[0]
    kind = "rsl_rl" if policy.suffix == ".pt" else "ppo"
    written, cfg, _ = check_loaded(kind, POLICY_LOADERS[policy.suffix], path)
    env_written = written.get("env") or {}
    if policy.suffix == ".pt":  # the config rh1 eval and rh1 view rebuild the policy's env from
        assert train_rsl.run_config_path(policy) == path
        want = {k: tuple(v) if isinstance(v, list) else v for k, v in env_written.items() if k in POLICY_ENV}
        assert policy_env_kwargs(str(policy)) == want
        state = torch.load(policy, map_location="cpu", weights_only=True)["actor_state_dict"]
        layers = _actor_layers(state, "mlp.")
        assert [w.shape[0] for w in layers[:-1]] == written["runner"]["actor"]["hidden_dims"]
        assert written["runner"].get("obs_groups", {"actor": ["policy"]})["actor"] == ["policy"]
        assert tuple(state["distribution.std_param"].shape) == (layers[-1].shape[0],)
        env = policy_vector_env(str(policy), 1, parallel=False)
        obs_n, act_n = env.single_observation_space.shape[0], env.single_action_space.shape[0]
        assert act_n == NJ + (2 if float(env_written.get("step_action", 0.0)) > 0 else 0)
        assert (layers[0].shape[1], layers[-1].shape[0]) == (obs_n, act_n)
        obs, _ = env.reset(seed=0)
        assert np.shape(make_policy(str(policy), env)(obs)) == (1, act_n)
    else:  # an SB3 zip on Rh1Walk-v0: its policy.pth
        import gymnasium as gym

        with zipfile.ZipFile(policy) as z:
            state = torch.load(io.BytesIO(z.read("policy.pth")), map_location="cpu", weights_only=True)
        layers = [*_actor_layers(state, "mlp_extractor.policy_net."), state["action_net.weight"]]
        assert [w.shape[0] for w in layers[:-1]] == written["ppo"]["policy_kwargs"]["net_arch"]
        env = gym.make("Rh1Walk-v0", **{k: tuple(v) if isinstance(v, list) else v for k, v in env_written.items()})
        obs_n, act_n = env.observation_space.shape[0], env.action_space.shape[0]
        assert act_n == NJ
        assert (layers[0].shape[1], layers[-1].shape[0]) == (obs_n, v0_policy_outputs(written, act_n))
        assert tuple(state["log_std"].shape) == (layers[-1].shape[0],)
    assert cfg["env"] == env_written


@pytest.mark.parametrize("kind", sorted(LOADERS))
def test_a_misspelled_field_is_refused(kind, tmp_path):
    """The check the tests above lean on: a shipped config with one field misspelled, at the top or in its env
    section, is refused with the misspelled name in the message."""
    src = next(p for k, p in RUN_CONFIGS if k == kind)
    cfg = yaml.safe_load(src.read_text())
    bad = tmp_path / src.name
    top = dict(cfg)
    top["sede"] = top.pop("seed", 0)
    bad.write_text(yaml.safe_dump(top))
    with pytest.raises(ValueError, match="sede"):
        LOADERS[kind](bad)
    env = dict(cfg, env={**(cfg.get("env") or {}), "residual_scael": 0.1})
    bad.write_text(yaml.safe_dump(env))
    with pytest.raises(ValueError, match="residual_scael"):
        LOADERS[kind](bad)


def test_a_missing_checkpoint_is_named_as_such(tmp_path):
    """A checkpoint path that is not there is reported as a missing checkpoint, not as a missing run config; a
    checkpoint without a config beside it still names the config."""
    with pytest.raises(FileNotFoundError, match=r"nope\.pt: no such checkpoint"):
        train_rsl.run_config_path(tmp_path / "nope.pt")
    (tmp_path / "alone.pt").write_bytes(b"")
    with pytest.raises(FileNotFoundError, match="no run config"):
        train_rsl.run_config_path(tmp_path / "alone.pt")
