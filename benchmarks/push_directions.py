"""Which pushes fell a controller: its falls on Rh1Walk-v1 by the push's direction against the stance foot.

    python benchmarks/push_directions.py --policy scripted:k_com=0.3,k_zmp=0.6,leak=3 --impulse 18 \
        --episodes 100 --seed 600 [--set capture_point_gain=1 …]

Every robot walks drawn commands for 20 s under pushes of exactly ``--impulse`` N·s every 2–4 s (the
``--push-levels`` condition of ``rh1 eval``, the same seeds give the same pushes). Each push is put in one of
four classes by its direction in the pelvis-heading frame at the push: *forward* and *backward* (within
45° of the heading, ahead or behind), else *toward the stance side* (the side of the foot on the floor, or, in
double support, of the foot that stays down for the next step) or *toward the swing side*. A push is *fatal*
when the episode ends by a fall before the next push. The table gives, per class, the pushes, the fatal ones
and their share, split by whether the reference was in single or double support at the push.

A swinging foot cannot step across the stance foot (``OnlineGait``: side steps go outward only), so a push
toward the stance side can be caught only by the step after the one in the air; the table shows how much of
a controller's falls that is.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

CLASSES = ("forward", "backward", "toward the stance side", "toward the swing side")


def classify(angle: float, stance: int) -> str:
    """The class of a push at ``angle`` (rad, from the pelvis heading, + to the left) with ``stance`` the foot
    on the floor (0 left, 1 right)."""
    c, s = math.cos(angle), math.sin(angle)
    if c >= math.cos(math.pi / 4):
        return "forward"
    if c <= -math.cos(math.pi / 4):
        return "backward"
    toward_left = s > 0.0
    return "toward the stance side" if toward_left == (stance == 0) else "toward the swing side"


def run(spec: str, impulse: float, episodes: int, seed: int, seconds: float = 20.0, **env_kwargs) -> list[dict]:
    """One batch of ``episodes`` robots; a record per push made before the control step in which its robot fell:
    robot, time, class, single support (bool), fatal (bool)."""
    from agents.policies import make_policy, policy_vector_env
    from rh1_env.gait.online import RING

    n = episodes
    kw = {"push_impulse": (impulse, impulse), "push_interval": (2.0, 4.0), **env_kwargs}
    env = policy_vector_env(spec, n, parallel=n > 1, **kw)
    core, sim = env.core, env.core.sim
    pushes: list[dict] = []
    push = sim.push
    alive = np.ones(n, dtype=bool)  # robots still in their first episode (a fallen one is reset and walks on)

    def recorded(body, force, duration, robots):
        cos_h, sin_h = core.heading()  # the pelvis heading the step action and capture-point stepping use
        k_all = core.sample_index() % RING
        R = core.gen.rings
        for i in robots:
            if not alive[i]:
                continue
            k = k_all[i]
            c, s = cos_h[i], sin_h[i]
            rel = math.atan2(-s * force[0] + c * force[1], c * force[0] + s * force[1])  # in the heading frame
            pushes.append(
                {
                    "robot": int(i),
                    "t": float(core.elapsed()[i]),
                    "class": classify(rel, int(R["stance"][i, k])),
                    "single": bool(R["phase"][i, k] > 0),
                }
            )
        return push(body, force, duration=duration, robots=robots)

    sim.push = recorded  # this env's simulator only: every push is recorded as the env makes it
    policy = make_policy(spec, env)
    obs, _ = env.reset(seed=list(range(seed, seed + n)))
    t_fall = np.full(n, np.inf)
    for t in range(round(seconds / core.control_dt)):
        obs, _, term, _, _ = env.step(policy(obs))
        t_fall[alive & term] = t * core.control_dt  # the start of the step that ended in the fall
        alive &= ~term
    out = [p for p in pushes if p["t"] < t_fall[p["robot"]]]
    for p in out:
        later = [q["t"] for q in out if q["robot"] == p["robot"] and q["t"] > p["t"]]
        p["fatal"] = bool(t_fall[p["robot"]] < min(later, default=math.inf))
    return out


def table(records: list[dict]) -> str:
    rows = [
        "| push direction | pushes | fatal | in single support: fatal / pushes | in double support |",
        "|---|---|---|---|---|",
    ]
    for c in CLASSES:
        r = [p for p in records if p["class"] == c]
        fatal = sum(p["fatal"] for p in r)
        single = [p for p in r if p["single"]]
        double = [p for p in r if not p["single"]]
        share = f"{100 * fatal / len(r):.0f} %" if r else "—"
        rows.append(
            f"| {c} | {len(r)} | {fatal} ({share}) | {sum(p['fatal'] for p in single)} / {len(single)} | "
            f"{sum(p['fatal'] for p in double)} / {len(double)} |"
        )
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default="scripted", help="scripted, scripted:GAINS, zero or a checkpoint (.pt, .zip)")
    ap.add_argument("--impulse", type=float, default=18.0, help="N·s of every push")
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--seed", type=int, default=600)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE", help="Rh1Walk-v1 arguments (a,b for a range)")
    args = ap.parse_args(argv)
    if args.impulse <= 0.0:
        raise SystemExit(f"--impulse must be > 0 N·s, got {args.impulse}")
    from agents.command_eval import parse_set

    env_kwargs = parse_set(args.set)
    t0 = time.perf_counter()
    records = run(args.policy, args.impulse, args.episodes, args.seed, args.seconds, **env_kwargs)
    falls = len({p["robot"] for p in records if p["fatal"]})
    print(table(records))
    print(
        f"{args.policy}, {args.impulse:g} N·s every 2–4 s, seeds {args.seed}–{args.seed + args.episodes - 1}: "
        f"{falls} of {args.episodes} fell after a push, {time.perf_counter() - t0:.0f} s"
    )


if __name__ == "__main__":
    main()
