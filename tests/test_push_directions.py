"""benchmarks/push_directions.py: the direction classes in closed form, and its push and fall bookkeeping against
the env's own counters on the same seeded episodes."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.push_directions import CLASSES, classify, run
from rh1_env.command_env import Rh1WalkV1VectorEnv


@pytest.mark.parametrize(
    ("degrees", "stance", "want"),
    [
        (0, 0, "forward"),
        (44, 1, "forward"),
        (-44, 0, "forward"),
        (180, 0, "backward"),
        (-136, 1, "backward"),
        (90, 0, "toward the stance side"),  # to the left, the left foot down
        (90, 1, "toward the swing side"),
        (-90, 1, "toward the stance side"),
        (-46, 0, "toward the swing side"),
        (134, 0, "toward the stance side"),
    ],
)
def test_a_push_is_classed_by_its_direction_against_the_stance_foot(degrees, stance, want) -> None:
    assert classify(math.radians(degrees), stance) == want


def test_pushes_and_fatal_ones_match_the_envs_counters() -> None:
    """The zero action under 18 N·s pushes, 8 robots, 6 s: each robot has as many records as the env counted
    pushes before it fell (``CommandCore.pushes``), and the robots with a fatal push are those that fell after at
    least one push, in a second, independent play of the same seeds."""
    n, seed, seconds = 8, 40, 6.0
    records = run("zero", 18.0, n, seed, seconds)
    assert {p["class"] for p in records} <= set(CLASSES)
    env = Rh1WalkV1VectorEnv(n, max_episode_steps=None, push_impulse=(18.0, 18.0), push_interval=(2.0, 4.0))
    env.reset(seed=list(range(seed, seed + n)))
    alive = np.ones(n, dtype=bool)
    pushes_at_end = np.zeros(n, dtype=np.int64)
    fell = np.zeros(n, dtype=bool)
    for _ in range(round(seconds / env.core.control_dt)):
        before = env.core.pushes.copy()
        _, _, term, _, _ = env.step(np.zeros((n, 21)))
        new = alive & term
        pushes_at_end[new] = before[new]  # pushes made before the step in which it fell ended
        fell |= new
        alive &= ~term
    pushes_at_end[alive] = env.core.pushes[alive]
    counts = np.bincount([p["robot"] for p in records], minlength=n)
    np.testing.assert_array_equal(counts, pushes_at_end)
    fatal = {p["robot"] for p in records if p["fatal"]}
    assert fatal == set(np.flatnonzero(fell & (pushes_at_end > 0)).tolist())
    assert fatal  # the zero action falls under such pushes


def test_set_arguments_are_parsed_and_bad_ones_named() -> None:
    """``--set`` (shared with ``agents.command_eval``): numbers and a,b ranges; a malformed item is named."""
    from agents.command_eval import parse_set

    assert parse_set(["capture_point_gain=1", "push_impulse=8,12"]) == {
        "capture_point_gain": 1.0,
        "push_impulse": (8.0, 12.0),
    }
    with pytest.raises(SystemExit, match="capture_point_gain"):
        parse_set(["capture_point_gain=x"])
    with pytest.raises(SystemExit, match="NAME=VALUE"):
        parse_set(["push_impulse"])
    assert parse_set(["gait_timing.t_single=0.4", "gait_timing.min_t_single=0.4", "step_action=0.1"]) == {
        "gait_timing": {"t_single": 0.4, "min_t_single": 0.4},
        "step_action": 0.1,
    }
    with pytest.raises(SystemExit, match=r"gait_timing\.FIELD"):
        parse_set(["gait_timing.=0.4"])
