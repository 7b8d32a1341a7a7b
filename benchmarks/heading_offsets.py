"""Where a policy's pelvis twist lives: the measurements behind ``docs/sim2sim.md`` ("Why the heading term could
not move the heading").

    python benchmarks/heading_offsets.py --policy runs/rsl_scratch_fine_e3m2_mixed/model_6605.pt [--episodes 20]

Plays ``--episodes`` commanded 20 s episodes of Rh1Walk-v1 (seeds from ``--seed`` 500, the tuning seeds; standing
starts, as ``rh1 eval``) and prints, by time since the reset:

- the signed offset ψ − ψ_ref of the pelvis heading from the reference pelvis's, wrapped to (−π, π];
- the signed offset of the soles' yaw from the reference soles' (the mean of the two);
- the signed yaw-rate error ω_z − ω_cmd;

then, over 2–20 s of the episodes still standing, the joints whose mean offset θ − θ_ref from the reference's
angles is largest, and the share of the policy's action components beyond the env's bound ±1 (where the env
clips them), with the joints whose mean action is furthest out.
"""

from __future__ import annotations

import argparse

import numpy as np

from agents.policies import make_policy, policy_vector_env
from rh1_env.command_core import quaternion_yaw, wrap_angle
from rh1_env.gait.online import RING

WINDOWS = ((0.0, 0.1), (0.1, 0.7), (0.7, 1.2), (1.2, 2.0), (2.0, 5.0), (5.0, 10.0), (10.0, 15.0), (15.0, 20.0))


def measure(policy: str, episodes: int = 20, seed: int = 500, seconds: float = 20.0) -> dict:
    """Per control step and robot: pelvis and sole yaw offsets, yaw-rate error, joint offsets, raw actions and
    whether the robot still stands (module doc)."""
    env = policy_vector_env(policy, episodes, parallel=episodes > 1)
    pol = make_policy(policy, env)
    obs, _ = env.reset(seed=list(range(seed, seed + episodes)))
    core, sim, rows = env.core, env.core.sim, np.arange(episodes)
    steps = round(seconds / core.control_dt)
    out = {k: [] for k in ("pelvis", "soles", "yaw_rate", "joints", "actions", "alive")}
    alive = np.ones(episodes, dtype=bool)
    for _ in range(steps):
        a = np.asarray(pol(obs))
        obs, _, term, _, info = env.step(a)
        alive &= ~term
        k = core.sample_index() % RING
        q_ref, feet_ref = core.gen.rings["q"][rows, k], core.gen.rings["feet"][rows, k]
        out["pelvis"].append(wrap_angle(quaternion_yaw(sim.q[:, 3:7]) - quaternion_yaw(q_ref[:, 3:7])))
        out["soles"].append(wrap_angle(sim.sole_poses()[:, :, 3] - feet_ref[:, :, 3]).mean(axis=1))
        out["yaw_rate"].append(info["velocity"][:, 2] - info["command"][:, 2])
        out["joints"].append(sim.q[:, 7:] - q_ref[:, 7:])
        out["actions"].append(a.copy())
        out["alive"].append(alive.copy())
    env.close()
    res = {k: np.array(v) for k, v in out.items()}
    res["dt"], res["joint_names"] = core.control_dt, list(core.model.joint_names)
    return res


def report(res: dict) -> None:
    dt, alive = res["dt"], res["alive"]
    print("| time since reset (s) | pelvis ψ − ψ_ref (rad) | soles' yaw − reference's (rad) | ω_z − ω_cmd (rad/s) |")
    print("|---|---|---|---|")
    for lo, hi in WINDOWS:
        sl = slice(round(lo / dt), round(hi / dt))
        m = alive[sl]
        p, s, w = (res[k][sl][m].mean() for k in ("pelvis", "soles", "yaw_rate"))
        print(f"| {lo:g}–{hi:g} | {p:+.3f} | {s:+.3f} | {w:+.3f} |")
    later = alive.copy()
    later[: round(2.0 / dt)] = False
    names = res["joint_names"]
    dq = res["joints"][later].mean(axis=0)
    order = np.argsort(-np.abs(dq))[:8]
    print("joints furthest from the reference's angles, 2–20 s (θ − θ_ref, rad):")
    print("  " + ", ".join(f"{names[j]} {dq[j]:+.3f}" for j in order))
    a = res["actions"][later]
    if a.size:
        ma = a.mean(axis=0)
        order = np.argsort(-np.abs(ma))[:8]
        print(f"action components beyond ±1: {(np.abs(a) > 1.0).mean():.1%}; furthest mean actions:")
        print("  " + ", ".join(f"{names[j]} {ma[j]:+.2f}" for j in order))
    robot_steps = res["pelvis"][alive].size
    neg = sum(res["pelvis"][alive[:, i], i].mean() < 0 for i in range(alive.shape[1]))
    print(f"episodes whose mean pelvis offset is negative: {neg} of {alive.shape[1]} ({robot_steps} robot-steps)")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default="agents/pretrained/rsl_scratch_fine_e3m2_mixed.pt")
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--seed", type=int, default=500)
    args = ap.parse_args(argv)
    report(measure(args.policy, args.episodes, args.seed))


if __name__ == "__main__":
    main()
