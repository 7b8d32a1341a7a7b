"""Why a policy does or does not transfer to the MuJoCo backend: the measurements behind ``docs/sim2sim.md``.

    python benchmarks/sim2sim_transfer.py [--policy agents/pretrained/rsl_scratch.pt] [--episodes 10]

1. **Outcome under one change at a time** (falls of ``--episodes`` 10 s episodes, seeds 9000…): each
   simulator at 1, 0.5 and 0.25 ms; MuJoCo with a stiffer/softer floor, more friction, softer friction rows
   (``impratio``), no joint stops; ours with no joint stops and a stiffer or softer tangential spring.
2. **Where the policy lives**: share of motor torques at the effort limit, of joint angles beyond the URDF
   limits, the deepest sole point's depth and the loaded soles' horizontal speed (ours, 1 ms).
3. **One control step from the same states** (states of the policy's own episodes on ours, pose mode):
   both simulators from each state with the same targets, the joint rates' difference after 20 ms, in the
   air (1 m up: PD, saturation, implicit damping, no floor) with and without joint stops, and on the floor.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import dynamics as dyn
from agents.policies import make_policy, policy_env_kwargs
from rh1_env.command_env import Rh1WalkV1VectorEnv
from rh1_env.core import leg_mask
from rh1_env.mujoco_sim import MujocoBatchSimulator


def falls(spec: str, backend: str, n: int, seconds: float = 10.0, floor=None, hook=None, **kw) -> tuple[int, dict]:
    """Falls of n episodes (seeds 9000 + i) and, on ours, where the policy lives (module doc, item 2)."""
    env = Rh1WalkV1VectorEnv(n, max_episode_steps=None, backend=backend, **policy_env_kwargs(spec), **kw)
    env.core.footsteps_in_info = False
    sim = env.core.sim
    if floor:
        sim.set_floor(**floor)
    if hook:
        hook(sim)
    policy = make_policy(spec, env)
    obs, _ = env.reset(seed=list(range(9000, 9000 + n)))
    m = sim.model
    alive = np.ones(n, dtype=bool)
    sat = beyond = count = 0
    depth, speed = [], []
    prev = sim.sole_poses()[:, :, :2].copy()
    for _ in range(round(seconds / env.core.control_dt)):
        obs, _, term, _, _ = env.step(policy(obs))
        up = alive & ~term
        sat += int((np.abs(sim.applied_torque[up]) >= m.effort_limit - 1e-6).sum())
        qj = sim.q[up, 7:]
        beyond += int(((qj > m.q_upper) | (qj < m.q_lower)).sum())
        count += int(up.sum()) * m.njoints
        soles = sim.sole_poses()
        loaded = (sim.foot_forces()[:, :, 2] > 0.3 * env.core.mg) & up[:, None]
        speed.append(np.linalg.norm(soles[:, :, :2] - prev, axis=2)[loaded] / env.core.control_dt)
        if hasattr(sim, "contact_positions"):
            z = sim.contact_positions()[up][:, :, 2]
            if z.size:
                depth.append(np.maximum(-z.min(axis=1), 0.0))
        prev = soles[:, :, :2].copy()
        alive &= ~term
    stats = {"saturated": sat / max(count, 1), "beyond_limits": beyond / max(count, 1)}
    if depth:
        stats["depth_mm"] = 1000 * float(np.median(np.concatenate(depth)))
    if speed:
        stats["sole_speed_mm_s"] = 1000 * float(np.mean(np.concatenate(speed)))
    return int(n - alive.sum()), stats


def one_step(spec: str, n: int = 4, steps: int = 400, every: int = 4) -> None:
    """Item 3 of the module doc."""
    env = Rh1WalkV1VectorEnv(n, max_episode_steps=None, **policy_env_kwargs(spec))
    env.core.footsteps_in_info = False
    cfg = env.core.config
    if cfg.action_mode != "pose":
        print(f"one-step comparison: only for pose-mode policies ({spec} is {cfg.action_mode})")
        return
    policy = make_policy(spec, env)
    obs, _ = env.reset(seed=list(range(9000, 9000 + n)))
    recs = []
    for t in range(steps):
        a = np.clip(policy(obs), -1.0, 1.0)
        if t % every == 0:
            tgt = env.core._pose + cfg.residual_scale * a
            recs += [(env.core.sim.q[i].copy(), env.core.sim.v[i].copy(), tgt[i].copy()) for i in range(n)]
        obs, *_ = env.step(a)
    m = dyn.rh1_model()
    leg = leg_mask(m)
    kp, kd = np.where(leg, cfg.kp_leg, cfg.kp_upper), np.where(leg, cfg.kd_leg, cfg.kd_upper)
    for label, lift, stops in (
        ("in the air, no joint stops", 1.0, False),
        ("in the air, joint stops", 1.0, True),
        ("on the floor, joint stops", 0.0, True),
        ("on the floor, no joint stops", 0.0, False),
    ):
        sc = None if stops else {"simulation": {"limit_frequency": 0.0}}
        sims = [dyn.BatchSimulator(1, config=sc), MujocoBatchSimulator(1, config=sc, parallel=False)]
        for s in sims:
            s.set_pd_gains(kp, kd)
        d = []
        for q, v, tgt in recs:
            q = q.copy()
            q[2] += lift
            out = []
            for s in sims:
                s.reset_robot(0, q, v)
                s.step(None, 20, tgt)
                out.append(s.v[0, 6:].copy())
            d.append(np.abs(out[0] - out[1]).max())
        print(
            f"  one control step from {len(recs)} of its states, {label}: joint-rate difference median "
            f"{np.median(d):.4f}, p90 {np.percentile(d, 90):.4f} rad/s"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default="agents/pretrained/rsl_scratch.pt")
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument(
        "--backend",
        nargs="+",
        choices=("ours", "mujoco"),
        default=["ours", "mujoco"],
        help="the outcome rows of these simulators (default both)",
    )
    ap.add_argument("--no-one-step", action="store_true", help="skip the one-step comparison (item 3)")
    args = ap.parse_args()
    P, n = args.policy, args.episodes

    def impratio(v):
        def hook(sim):
            sim.mjmodel.opt.impratio = v

        return hook

    def no_stops(sim):
        sim.mjmodel.jnt_limited[:] = 0

    cases = [
        ("ours, 1 ms", "ours", {}),
        ("ours, 0.5 ms", "ours", {"sim_config": {"simulation": {"dt": 0.0005}}}),
        ("ours, 0.25 ms", "ours", {"sim_config": {"simulation": {"dt": 0.00025}}}),
        ("ours, no joint stops", "ours", {"sim_config": {"simulation": {"limit_frequency": 0.0}}}),
        (
            "ours, tangential spring 1e6 N/m, 300 N·s/m",
            "ours",
            {"floor": {"tangential_stiffness": 1e6, "tangential_damping": 300.0}},
        ),
        ("ours, tangential spring 1e4 N/m", "ours", {"floor": {"tangential_stiffness": 1e4}}),
        ("mujoco, 1 ms", "mujoco", {}),
        ("mujoco, 0.5 ms", "mujoco", {"sim_config": {"simulation": {"dt": 0.0005}}}),
        ("mujoco, 0.25 ms", "mujoco", {"sim_config": {"simulation": {"dt": 0.00025}}}),
        ("mujoco, floor 2e5 N/m", "mujoco", {"floor": {"stiffness": 2e5}}),
        ("mujoco, floor 5e4 N/m", "mujoco", {"floor": {"stiffness": 5e4}}),
        ("mujoco, μ 1.6", "mujoco", {"floor": {"friction": 1.6}}),
        ("mujoco, impratio 100 (softer friction rows)", "mujoco", {"hook": impratio(100.0)}),
        ("mujoco, no joint stops", "mujoco", {"hook": no_stops}),
    ]
    print(f"{P}: {n} episodes of 10 s, seeds 9000–{9000 + n - 1}")
    for label, backend, kw in cases:
        if backend not in args.backend:
            continue
        t0 = time.perf_counter()
        f, st = falls(P, backend, n, **kw)
        extra = ", ".join(f"{k} {v:.3g}" for k, v in st.items())
        print(f"  {label:<46} falls {f}/{n}   ({extra}; {time.perf_counter() - t0:.0f} s)", flush=True)
    if not args.no_one_step:
        one_step(P)


if __name__ == "__main__":
    main()
