"""Why a policy does or does not transfer to the MuJoCo backend: the measurements behind ``docs/sim2sim.md``.

    python benchmarks/sim2sim_transfer.py [--policy runs/retired/rsl_scratch.pt] [--episodes 10]

1. **Outcome under one change at a time** (falls of ``--episodes`` 10 s episodes, seeds 9000…): each
   simulator at 1, 0.5 and 0.25 ms; MuJoCo with a stiffer/softer floor, more friction, softer friction rows
   (``impratio``), no joint stops; ours with no joint stops and a stiffer or softer tangential spring.
2. **Where the policy lives**: share of motor torques at the effort limit, of joint angles beyond the URDF
   limits, the deepest sole point's depth and the loaded soles' horizontal speed (ours, 1 ms).
3. **One control step from the same states** (states of the policy's own episodes on ours, pose mode):
   both simulators from each state with the same targets, the joint rates' difference after 20 ms, in the
   air (1 m up: PD, saturation, implicit damping, no floor) with and without joint stops, and on the floor.
4. **Time step and tangential spring** (``--convergence``; the same kind of states, on the floor): the
   joint-rate difference after one control step between the simulators at 1, 0.5, 0.25 and 0.1 ms; each
   simulator against its own 0.1 ms answer (how far its step is from converged); and at 1, 0.5 and 0.25 ms
   with our tangential anchor spring stiffer (MuJoCo's friction rows have no spring), without joint stops,
   and with MuJoCo's impedance d at 0.001 (the O(d) of the normal-force mapping).
5. **When the falls come** (``--fall-times SEED``; ``rh1 eval``'s commanded 20 s episodes of ``--episodes`` seeds
   from SEED, on each ``--backend``): the seed and time of each fall, to tell falls from a standing start (the
   evaluation's episodes start standing, training's at ``reference_init``) from falls during the walk.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import dynamics as dyn
from agents.policies import make_policy, policy_env_kwargs, policy_vector_env
from rh1_env.core import leg_mask
from rh1_env.mujoco_sim import MujocoBatchSimulator
from rh1_env.rsl_rl_env import group_sim_config


def falls(spec: str, backend: str, n: int, seconds: float = 10.0, floor=None, hook=None, **kw) -> tuple[int, dict]:
    """Falls of n episodes (seeds 9000 + i) and, on ours, where the policy lives (module doc, item 2)."""
    own = policy_env_kwargs(spec)
    changed = "sim_config" in kw  # the policy on purpose on other simulator settings: over its own, unchecked
    if changed:
        kw = {**kw, "sim_config": group_sim_config(own.get("sim_config"), kw["sim_config"])}
    env = policy_vector_env(spec, n, backend=backend, **kw)
    sim = env.core.sim
    if floor:
        sim.set_floor(**floor)
    if hook:
        hook(sim)
    policy = make_policy(spec, None if changed and spec.endswith(".pt") else env)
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


def policy_states(
    spec: str, n: int = 4, steps: int = 400, every: int = 4
) -> tuple[list, np.ndarray, np.ndarray] | None:
    """(q, v, PD targets) every ``every`` control steps of ``n`` of the policy's own episodes on ours (seeds
    9000…, the policy's env settings), and the env's PD gains (kp, kd); pose-mode policies only (else None)."""
    env = policy_vector_env(spec, n)
    cfg = env.core.config
    if cfg.action_mode != "pose":
        return None
    policy = make_policy(spec, env)
    obs, _ = env.reset(seed=list(range(9000, 9000 + n)))
    recs = []
    for t in range(steps):
        a = np.clip(policy(obs), -1.0, 1.0)
        if t % every == 0:
            tgt = env.core._pose + cfg.residual_scale * a
            recs += [(env.core.sim.q[i].copy(), env.core.sim.v[i].copy(), tgt[i].copy()) for i in range(n)]
        obs, *_ = env.step(a)
    leg = leg_mask(env.core.model)
    return recs, np.where(leg, cfg.kp_leg, cfg.kp_upper), np.where(leg, cfg.kd_leg, cfg.kd_upper)


def sim_pair(config, kp: np.ndarray, kd: np.ndarray) -> list:
    """One robot on ours and one on MuJoCo (serial), both on ``config`` with the PD gains (kp, kd)."""
    sims = [dyn.BatchSimulator(1, config=config), MujocoBatchSimulator(1, config=config, parallel=False)]
    for s in sims:
        s.set_pd_gains(kp, kd)
    return sims


def step_rates(sim, recs: list, lift: float = 0.0) -> np.ndarray:
    """Joint rates after one control step (20 ms) of a one-robot simulator from each recorded state."""
    out = []
    for q, v, tgt in recs:
        q = q.copy()
        q[2] += lift
        sim.reset_robot(0, q, v)
        sim.step(None, round(0.02 / sim.dt), tgt)
        out.append(sim.v[0, 6:].copy())
    return np.array(out)


def _stats(d: np.ndarray) -> str:
    d = np.abs(d).max(axis=1)
    return f"median {np.median(d):.3f}, p90 {np.percentile(d, 90):.3f} rad/s"


def convergence(spec: str) -> None:
    """Item 4 of the module doc."""
    import rh1_env.mujoco_sim as mjs

    got = policy_states(spec, every=8)
    if got is None:
        print(f"convergence: only for pose-mode policies ({spec})")
        return
    recs, kp, kd = got
    print(f"  one control step from {len(recs)} of its states, on the floor (joint rates, max over joints):")

    def pair(dt, floor=None, stops=True, d=mjs.IMPEDANCE):
        sc = {"simulation": {"dt": dt, **({} if stops else {"limit_frequency": 0.0})}}
        if floor:
            sc["floor"] = floor
        keep, mjs.IMPEDANCE = mjs.IMPEDANCE, d
        try:
            sims = sim_pair(sc, kp, kd)
        finally:
            mjs.IMPEDANCE = keep
        return [step_rates(s, recs) for s in sims]

    runs = {dt: pair(dt) for dt in (0.001, 0.0005, 0.00025, 0.0001)}
    for dt, (a, b) in runs.items():
        print(f"    {dt * 1e3:g} ms, ours vs MuJoCo: {_stats(a - b)}")
    for k, name in enumerate(("ours", "MuJoCo")):
        for dt in (0.001, 0.0005, 0.00025):
            print(f"    {name} at {dt * 1e3:g} ms vs its own 0.1 ms: {_stats(runs[dt][k] - runs[0.0001][k])}")
    for dt in (0.001, 0.0005, 0.00025):
        for kt, dtg in ((1e6, 300.0), (3e6, 500.0), (1e7, 1000.0)):
            a, b = pair(dt, {"tangential_stiffness": kt, "tangential_damping": dtg})
            print(f"    {dt * 1e3:g} ms, our tangential spring {kt:.0e} N/m, {dtg:g} N·s/m: {_stats(a - b)}")
    a, b = pair(0.00025, stops=False)
    print(f"    0.25 ms, no joint stops on either: {_stats(a - b)}")
    a, b = pair(0.00025, d=0.001)
    print(f"    0.25 ms, MuJoCo's impedance d 0.001 (shipped {mjs.IMPEDANCE:g}): {_stats(a - b)}")


def one_step(spec: str, n: int = 4, steps: int = 400, every: int = 4) -> None:
    """Item 3 of the module doc."""
    got = policy_states(spec, n, steps, every)
    if got is None:
        print(f"one-step comparison: only for pose-mode policies ({spec})")
        return
    recs, kp, kd = got
    own = policy_env_kwargs(spec).get("sim_config")  # the policy's simulator settings (None: configs/sim.yaml)
    for label, lift, stops in (
        ("in the air, no joint stops", 1.0, False),
        ("in the air, joint stops", 1.0, True),
        ("on the floor, joint stops", 0.0, True),
        ("on the floor, no joint stops", 0.0, False),
    ):
        sc = group_sim_config(own, None if stops else {"simulation": {"limit_frequency": 0.0}})
        sims = sim_pair(sc, kp, kd)
        d = np.abs(step_rates(sims[0], recs, lift) - step_rates(sims[1], recs, lift)).max(axis=1)
        print(
            f"  one control step from {len(recs)} of its states, {label}: joint-rate difference median "
            f"{np.median(d):.4f}, p90 {np.percentile(d, 90):.4f} rad/s"
        )


def fall_times(spec: str, backends: list[str], seed: int, n: int, batch: int = 50) -> None:
    """Item 5 of the module doc."""
    from agents.eval_v1 import play

    seeds = list(range(seed, seed + n))
    chunks = [seeds[i : i + batch] for i in range(0, n, batch)]
    for backend in backends:
        t = np.concatenate([play(spec, c, 20.0, backend=backend)["fall_s"] for c in chunks])
        fell = np.flatnonzero(~np.isnan(t))
        when = ", ".join(f"{seeds[i]} at {t[i]:.1f} s" for i in fell[np.argsort(t[fell])])
        print(f"  {backend}: {len(fell)} / {n} fell{': ' + when if len(fell) else ''}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--policy", default="runs/retired/rsl_scratch.pt", help="default: the retired 1 ms stage 1 the tables are of"
    )
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument(
        "--backend",
        nargs="+",
        choices=("ours", "mujoco"),
        default=["ours", "mujoco"],
        help="the outcome rows of these simulators (default both)",
    )
    ap.add_argument("--no-one-step", action="store_true", help="skip the one-step comparison (item 3)")
    ap.add_argument(
        "--convergence", action="store_true", help="only item 4: the time step and the tangential spring, one step"
    )
    ap.add_argument(
        "--fall-times", type=int, default=None, metavar="SEED", help="only item 5: when rh1 eval's episodes fall"
    )
    args = ap.parse_args()
    P, n = args.policy, args.episodes
    if not Path(P).is_file():
        hint = " (a retired policy: the README's 'Sim-to-sim on MuJoCo' restores it from git)" if "retired" in P else ""
        ap.error(f"--policy {P}: no such checkpoint{hint}")
    if args.fall_times is not None:
        print(f"{P}: falls of {n} commanded 20 s episodes, seeds {args.fall_times}–{args.fall_times + n - 1}")
        fall_times(P, args.backend, args.fall_times, n)
        return
    if args.convergence:
        print(f"{P}: time step and tangential spring")
        convergence(P)
        return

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
