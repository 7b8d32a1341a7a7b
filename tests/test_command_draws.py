"""benchmarks/command_draws.py: its replay of a seed's commands against the env's own commands on a seeded episode,
and its time-weighted means against a hand count."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents.policies import make_policy, policy_vector_env
from benchmarks.command_draws import draw_stats, schedule


def test_the_replayed_commands_are_the_envs() -> None:
    """Two robots under the scripted controller for 6 s: each command the env gives them (``core.command``, read
    every control step) is the replay's, in the same order, and is seen within two control steps of the replayed
    time (the env checks for a due change before a step, and the new command is read after the next one). The seeds
    are picked by the replay for a first change before 5 s, so a replay that drew the interval before the command, or
    from the wrong generator, differs."""
    env = policy_vector_env("scripted", 1, parallel=False)
    seeds = [s for s in range(500, 600) if len(sc := schedule(env.core, s, 6.0)) > 1 and sc[1][0] < 5.0][:2]
    env.close()
    assert len(seeds) == 2
    env = policy_vector_env("scripted", 2, parallel=False)
    policy = make_policy("scripted", env)
    obs, _ = env.reset(seed=seeds)
    core = env.core
    seen = [[(0.0, core.command[i].copy())] for i in range(2)]
    for t in range(1, round(6.0 / core.control_dt) + 1):
        obs, _, term, _, _ = env.step(policy(obs))
        assert not term.any()  # a reset would start a new command generator
        for i in range(2):
            if not np.array_equal(core.command[i], seen[i][-1][1]):
                seen[i].append((t * core.control_dt, core.command[i].copy()))
    for i, s in enumerate(seeds):
        want = schedule(core, s, 6.0)
        assert len(want) == len(seen[i]) >= 2
        for (t_want, c_want), (t_seen, c_seen) in zip(want, seen[i], strict=True):
            np.testing.assert_array_equal(c_seen, c_want)
            assert 0.0 <= t_seen - t_want <= 2.0 * core.control_dt + 1e-9
    env.close()


def test_draw_stats_weights_by_time() -> None:
    """The means of one seed against a hand count over its replayed schedule."""
    env = policy_vector_env("scripted", 1, parallel=False)
    sc = schedule(env.core, 500, 20.0)
    ends = [t for t, _ in sc[1:]] + [20.0]
    vx = sum((e - t) * abs(c[0]) for (t, c), e in zip(sc, ends, strict=True)) / 20.0
    stats = draw_stats(env.core, [500], 20.0)
    env.close()
    assert abs(stats["|vx| (m/s)"] - vx) < 1e-12
    assert stats["changes"] == len(sc) - 1
