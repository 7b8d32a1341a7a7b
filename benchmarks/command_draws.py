"""Whether two sets of seeds draw different commands: the measurement behind ``docs/sim2sim.md``'s remark on the
tuning and held-out seeds.

    python benchmarks/command_draws.py [--policy P] [--seeds 500 11000] [--episodes 200] [--seconds 20]

Rh1Walk-v1 draws each robot's commands from its own generator, made at the reset from the robot's seed before anything
else is drawn from it (``CommandCore.reset_robot``): a first command, then a new one every ``command_interval``, each
drawn with its duration by ``CommandCore.next_command`` (whose ``draw_command`` redraws the combinations the legs
cannot reach). The commands of an episode therefore depend on its seed alone, not on the physics or the policy, and
are replayed here without stepping the simulator. The replay is checked against the env's own first command for every
seed (a mismatch is an error, not a number); against a whole 20 s scripted episode of seeds 500 and 11000 it gave the
env's commands, each within 0.04 s of the time the env applied it. Per seed set it prints the time-weighted means of
|vx|, |vy|, |ωz| and of the share of time at the zero command over the first ``--seconds``, the mean number of command
changes, and the mean largest change of vx. The policy sets the env settings (``--policy``, default the scripted
controller's: the v1 defaults).
"""

from __future__ import annotations

import argparse

import numpy as np
from gymnasium.utils import seeding

from agents.policies import policy_vector_env


def schedule(core, seed: int, seconds: float) -> list[tuple[float, np.ndarray]]:
    """(start time, command) of each command that robot ``seed`` is given in its first ``seconds``, as
    ``CommandCore.reset_robot`` and ``_commands_due`` draw them (``CommandCore.next_command``)."""
    g = np.random.default_rng(seeding.np_random(seed)[0].integers(2**63))
    out, t = [], 0.0
    while not out or t < seconds:
        c, lasts = core.next_command(g)
        out.append((t, c))
        t += lasts
    return out


def draw_stats(core, seeds: list[int], seconds: float) -> dict[str, float]:
    """The time-weighted means of |vx|, |vy|, |ωz| and of the zero command, the mean number of changes and the
    mean largest |Δvx| of ``seeds``' commands (module doc)."""
    sums, time, changes, jumps = np.zeros(4), 0.0, [], []
    for s in seeds:
        sc = schedule(core, s, seconds)
        ends = [t for t, _ in sc[1:]] + [seconds]
        for (t, c), end in zip(sc, ends, strict=True):
            sums += (end - t) * np.array([abs(c[0]), abs(c[1]), abs(c[2]), float(not np.any(c))])
            time += end - t
        changes.append(len(sc) - 1)
        jumps.append(max((abs(sc[k][1][0] - sc[k - 1][1][0]) for k in range(1, len(sc))), default=0.0))
    m = sums / time
    return {
        "|vx| (m/s)": m[0],
        "|vy| (m/s)": m[1],
        "|wz| (rad/s)": m[2],
        "zero command": m[3],
        "changes": float(np.mean(changes)),
        "largest |dvx| (m/s)": float(np.mean(jumps)),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--policy", default="scripted", help="whose env settings (default: the v1 defaults)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[500, 11000], help="first seed of each set")
    ap.add_argument("--episodes", type=int, default=200, help="seeds per set")
    ap.add_argument("--seconds", type=float, default=20.0, help="episode length (s)")
    args = ap.parse_args(argv)
    env = policy_vector_env(args.policy, 1, parallel=False)
    core = env.core
    for first in args.seeds:
        seeds = list(range(first, first + args.episodes))
        for s in seeds:  # the replay against the env's own first command
            env.reset(seed=[s])
            if not np.array_equal(core.command[0], schedule(core, s, args.seconds)[0][1]):
                raise RuntimeError(f"seed {s}: the replayed first command differs from the env's; see reset_robot")
        stats = draw_stats(core, seeds, args.seconds)
        print(f"seeds {first}–{first + args.episodes - 1}: " + ", ".join(f"{k} {v:.4f}" for k, v in stats.items()))
    env.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
