"""The scripted teacher of a kick-started rsl_rl run (agents.teacher, ``teacher`` in an rsl_rl YAML): it acts as
the scripted controller does on the same robots, its filter is cleared per robot at an episode's end, the DAgger
phase teaches the actor the scripted controller's actions (the controller is the oracle), PPO starts from the
student, and bad ``teacher`` fields are named."""

from __future__ import annotations

import copy
import csv

import numpy as np
import pytest
import torch

pytest.importorskip("rsl_rl")

from agents.scripted import ScriptedPolicy
from agents.teacher import ScriptedTeacher
from agents.train_rsl import RslRlPolicy, load_config, train
from rh1_env.command_env import Rh1WalkV1VectorEnv
from rh1_env.rsl_rl_env import RslRlVecEnv

RESIDUAL = {"action_mode": "residual", "feedforward": True, "residual_scale": 0.1, "reference_init": [0.0, 4.0]}
TINY = {
    "seed": 5,
    "n_envs": 32,
    "max_iterations": 13,
    "max_episode_length": 200,
    "torch_threads": 1,
    "teacher": {"iterations": 10, "critic_warmup": 2, "num_learning_epochs": 5, "gradient_length": 2},
    "env": RESIDUAL,
    "runner": {
        "num_steps_per_env": 16,
        "save_interval": 1,
        "obs_groups": {"actor": ["policy"], "critic": ["critic"]},
        "algorithm": {"class_name": "PPO", "num_learning_epochs": 1, "num_mini_batches": 2},
        "actor": {
            "class_name": "MLPModel",
            "hidden_dims": [64, 64],
            "obs_normalization": True,
            "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": 0.05},
        },
        "critic": {"class_name": "MLPModel", "hidden_dims": [16], "obs_normalization": True},
    },
}


def test_the_teacher_acts_as_the_scripted_controller_and_resets_per_robot() -> None:
    """Played side by side on two identical batches of robots, the teacher's actions are the scripted
    controller's, step for step; a reset clears only the robots named (their actions start again from an
    empty filter, the others' keep theirs)."""
    env = RslRlVecEnv(
        3, seed=2, max_episode_length=1000, **{k: tuple(v) if isinstance(v, list) else v for k, v in RESIDUAL.items()}
    )
    obs = env.get_observations()
    teacher = ScriptedTeacher(obs, {"teacher": ["policy"]}, "teacher", 21)
    teacher.attach(env)
    ref = ScriptedPolicy(env)
    for _ in range(30):
        a = teacher(obs)
        b = ref(obs["policy"].numpy().astype(np.float64))
        np.testing.assert_array_equal(a.numpy(), b.astype(np.float32))
        obs, _, done, _ = env.step(a)
        assert not done.any()
    assert np.abs(b).max() > 0.05  # the stabiliser is acting
    teacher.reset(torch.tensor([0, 1, 0]))
    ref_fresh = ScriptedPolicy(env)
    a = teacher(obs).numpy()
    fresh = ref_fresh(obs["policy"].numpy().astype(np.float64)).astype(np.float32)
    np.testing.assert_array_equal(a[1], fresh[1])  # robot 1's filter starts again
    assert not np.allclose(a[0], fresh[0]) and not np.allclose(a[2], fresh[2])


def test_the_teacher_asks_for_capture_point_steps_through_the_step_action() -> None:
    """With the env's step action on, the teacher's 21 joint numbers are the scripted controller's and its 2 step
    numbers ask for capture-point stepping with its ``step_gain`` (``CommandCore.capture_point_step_action``);
    without a gain, a zero step. Pushed robots, so that the steps move."""
    kw = {**RESIDUAL, "step_action": 0.15, "push_impulse": (15.0, 15.0), "push_interval": (1.0, 2.0)}
    env = RslRlVecEnv(
        3, seed=2, max_episode_length=1000, **{k: tuple(v) if isinstance(v, list) else v for k, v in kw.items()}
    )
    obs = env.get_observations()
    assert env.num_actions == 23
    teacher = ScriptedTeacher(obs, {"teacher": ["policy"]}, "teacher", 23, step_gain=1.0)
    teacher.attach(env)
    still = ScriptedTeacher(obs, {"teacher": ["policy"]}, "teacher", 23)
    still.attach(env)
    ref = ScriptedPolicy(env)
    moved = 0
    for _ in range(150):
        want = env.core.capture_point_step_action(1.0)
        a = teacher(obs)
        np.testing.assert_array_equal(
            a[:, :21].numpy(), ref(obs["policy"].numpy().astype(np.float64)).astype(np.float32)
        )
        np.testing.assert_array_equal(a[:, 21:].numpy(), want.astype(np.float32))
        assert not still(obs)[:, 21:].any()
        moved += int(np.abs(want).max() > 0)
        obs, _, done, _ = env.step(a)
        if done.any():
            break
    assert moved > 10
    with pytest.raises(ValueError, match="23 numbers"):
        ScriptedTeacher(obs, {"teacher": ["policy"]}, "teacher", 21).attach(env)


def test_the_teacher_phase_teaches_the_scripted_actions_and_ppo_starts_from_them(tmp_path) -> None:
    """After the DAgger phase the student's actions are nearer the scripted controller's than the untrained
    actor's (on robots it never saw: another seed), PPO's first checkpoint is the student, one curve and one
    iteration count cover both phases, and the teacher phase's checkpoint plays.

    The same seed trains the same numbers: the teacher phase's student, bit for bit (CPU torch, one thread)."""
    run = train(copy.deepcopy(TINY), name="kick", out=tmp_path, progress=False)
    rows = list(csv.DictReader(open(run / "curve.csv")))
    its = [int(r["iteration"]) for r in rows]
    assert its == list(range(len(its))) and len(its) == TINY["max_iterations"]
    teach_last = torch.load(run / "teacher" / "final_model.pt", weights_only=False)
    k = int(teach_last["iter"])
    assert 0 <= k < len(its) - 1
    first_ppo = torch.load(run / f"model_{k + 1}.pt", weights_only=False)
    # critic_warmup: the actor is held for PPO's first iterations, so its first checkpoint has the student's
    # network (its observation normaliser goes on counting the observations, as in every rsl_rl run)
    weights = [n for n in teach_last["student_state_dict"] if "normalizer" not in n]
    assert any(n.startswith("mlp.") for n in weights)
    for name in weights:
        assert torch.equal(first_ppo["actor_state_dict"][name], teach_last["student_state_dict"][name]), name
    assert not torch.equal(  # and PPO moves it afterwards
        torch.load(run / "final_model.pt", weights_only=False)["actor_state_dict"]["mlp.0.weight"],
        teach_last["student_state_dict"]["mlp.0.weight"],
    )

    again = train(copy.deepcopy({**TINY, "max_iterations": 11}), name="again", out=tmp_path, progress=False)
    same = torch.load(again / "teacher" / "final_model.pt", weights_only=False)["student_state_dict"]
    assert all(torch.equal(w, same[n]) for n, w in teach_last["student_state_dict"].items())
    student = RslRlPolicy(run / "teacher" / "final_model.pt")
    venv = Rh1WalkV1VectorEnv(
        8, parallel=False, **{k: tuple(v) if isinstance(v, list) else v for k, v in RESIDUAL.items()}
    )
    obs, _ = venv.reset(seed=900)
    teacher = ScriptedPolicy(venv)
    err, size = 0.0, 0.0
    for i in range(60):
        target = teacher(obs)
        if i >= 10:  # once the stabiliser's filter is under way
            err += float(np.mean((student(obs) - target) ** 2))
            size += float(np.mean(target**2))
        obs, *_ = venv.step(target)
    # on robots it never saw, the student's error is well below the teacher's action itself (the zero action's
    # error); an untrained actor's is 1-3 times it. (10 iterations of 512 samples: a real run's teacher phase
    # has hundreds of 4096, docs/baselines.md.)
    assert err < 0.8 * size, (err, size)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"teacher": {"critic_warmup": 3}}, "teacher.minutes or teacher.iterations is needed"),
        ({"teacher": {"iterations": 13}}, r"teacher.iterations must be an integer in \[1, max_iterations = 13\)"),
        ({"teacher": {"minutes": 1, "epochs": 3}}, "unknown teacher field"),
        ({"teacher": {"minutes": -1}}, "teacher.minutes must be a positive"),
        ({"teacher": {"minutes": 5}, "max_minutes": 5}, "must be below max_minutes"),
        ({"teacher": {"minutes": 1, "critic_warmup": -1}}, "teacher.critic_warmup must be an integer"),
        ({"teacher": {"minutes": 1, "learning_rate": float("nan")}}, "teacher.learning_rate must be a positive"),
        ({"teacher": {"minutes": 1, "gains": [0.4]}}, "teacher.gains must be a mapping"),
        ({"teacher": {"minutes": 1}, "env": {**RESIDUAL, "action_mode": "pose"}}, "teacher needs env.action_mode"),
        ({"teacher": [1]}, "teacher must be a mapping"),
        ({"teacher": {"minutes": 1, "step_gain": 1.0}}, "teacher.step_gain needs env.step_action"),
        ({"teacher": {"minutes": 1, "step_gain": -1.0}}, "teacher.step_gain must be a number"),
    ],
)
def test_bad_teacher_fields_are_named(change, match) -> None:
    with pytest.raises(ValueError, match=match):
        load_config({**TINY, **change})


def test_unknown_teacher_gains_are_named(tmp_path) -> None:
    cfg = copy.deepcopy(TINY)
    cfg["teacher"]["gains"] = {"k_cog": 0.4}
    with pytest.raises(ValueError, match=r"teacher\.gains: unknown field"):
        train(cfg, name="badgains", out=tmp_path, progress=False)
