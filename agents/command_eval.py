"""Commanded walking on Rh1Walk-v1: falls, velocity and yaw-rate tracking, ZMP in the support polygon.

    python -m agents.command_eval --episodes 200 --seed 1000          # the scripted policy, drawn commands
    python -m agents.command_eval --policy zero --episodes 50
    python -m agents.command_eval --constant 0.19,0,0 --seconds 60 --episodes 4

Episodes run ``--batch`` at a time in the native vector env (episode i has seed ``seed + i``).
Metrics, per episode, then averaged over episodes:

- *falls*: episodes terminated before the time limit;
- *velocity error*: |v̄ − v̄_cmd| over the walking time, v̄ the COG displacement over one stride
  window (``--window``, 1.7 s = two steps, which averages out the sway from foot to foot) in the
  pelvis heading frame divided by the window, v̄_cmd the mean command over the same window;
  walking time = windows whose command is non-zero throughout; fallen episodes count until the fall;
- *yaw-rate error*: |Δψ / window − mean ω_cmd| over the same windows;
- *ZMP in support polygon*: share of single-support steps whose measured ZMP lies inside the
  reference's support polygon (the stance foot's rectangle).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass

import numpy as np

from rh1_env.command_env import Rh1WalkV1VectorEnv
from rh1_env.gait.online import RING


@dataclass(frozen=True)
class CommandMetrics:
    episodes: int
    falls: int
    velocity_error: float  # m/s
    yaw_rate_error: float  # rad/s
    zmp_in_support: float  # fraction of single-support steps
    walking_seconds: float  # mean per episode

    def row(self, label: str) -> str:
        return (
            f"| {label} | {self.episodes} | {self.falls} ({100 * self.falls / self.episodes:.1f} %) | "
            f"{self.velocity_error:.4f} | {self.yaw_rate_error:.4f} | {100 * self.zmp_in_support:.1f} % | "
            f"{self.walking_seconds:.1f} |"
        )


HEADER = (
    "| controller | episodes | falls | velocity error (m/s) | yaw-rate error (rad/s) | ZMP in support polygon | "
    "walking s / episode |\n|---|---|---|---|---|---|---|"
)


def run(
    policy: str = "scripted",
    episodes: int = 200,
    seed: int = 1000,
    batch: int = 50,
    seconds: float = 20.0,
    constant: tuple[float, float, float] | None = None,
    window: float = 1.7,
    progress: bool = True,
    **env_kwargs,
) -> CommandMetrics:
    """Play ``episodes`` episodes (module doc) and return their metrics."""
    from agents.scripted import ScriptedPolicy

    steps = round(seconds * 50)
    falls = 0
    ev_all, ew_all, zin, zn, walk = [], [], 0, 0, []
    done_eps = 0
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=episodes, desc=f"{policy} on Rh1Walk-v1", unit="episode")
    while done_eps < episodes:
        n = min(batch, episodes - done_eps)
        env = Rh1WalkV1VectorEnv(n, max_episode_steps=None, **env_kwargs)
        opts = None if constant is None else {"command": np.array(constant, dtype=float)}
        obs, _ = env.reset(seed=seed + done_eps, options=opts)
        pol = ScriptedPolicy(env) if policy == "scripted" else None
        core = env.core
        W = round(window / core.control_dt)
        com = np.zeros((steps + 1, n, 2))
        yaw = np.zeros((steps + 1, n))
        cmd = np.zeros((steps + 1, n, 3))
        alive = np.ones(n, dtype=bool)
        end = np.full(n, steps, dtype=np.int64)

        def snap(t: int, core=core, com=com, yaw=yaw, cmd=cmd) -> None:
            q = core.sim.q
            com[t] = core.sim.com()[:, :2]
            yaw[t] = 2.0 * np.arctan2(q[:, 5], q[:, 6])
            cmd[t] = core.command

        snap(0)
        s = env.observation_structure
        for t in range(1, steps + 1):
            a = pol(obs) if pol is not None else np.zeros((n, core.nj))
            obs, _, term, _, _ = env.step(a)
            snap(t)
            # ZMP in the reference support polygon, single support only, robots still up
            k = core.sample_index() % RING
            R = core.gen.rings
            ph = R["phase"][np.arange(n), k]
            sel = np.flatnonzero(alive & (ph > 0) & (obs[:, s["foot_force"]].sum(axis=1) > 0))
            if len(sel):
                st = np.where(ph[sel] == 1, 0, 1)
                f = R["feet"][sel, k[sel], st]  # (m, 4) the stance sole: the support polygon is its rectangle
                d = core.sim.zmp()[sel, :2] - f[:, :2]
                c, sn = np.cos(f[:, 3]), np.sin(f[:, 3])
                lx, ly = c * d[:, 0] + sn * d[:, 1], -sn * d[:, 0] + c * d[:, 1]
                p = core.params
                zin += int(np.sum((np.abs(lx) <= 0.5 * p.foot_length) & (np.abs(ly) <= 0.5 * p.foot_width)))
                zn += len(sel)
            fell = term & alive
            end[fell] = t
            falls += int(fell.sum())
            alive &= ~term
        yaw = np.unwrap(yaw, axis=0)
        for i in range(n):
            ev, ew, w = [], [], 0
            for t in range(W, int(end[i]) + 1):
                c = cmd[t - W + 1 : t + 1, i]
                if np.any(np.all(np.abs(c) < 1e-12, axis=1)):
                    continue
                d = com[t, i] - com[t - W, i]
                h = yaw[t - W // 2, i]
                vh = np.array([np.cos(h) * d[0] + np.sin(h) * d[1], -np.sin(h) * d[0] + np.cos(h) * d[1]])
                vh /= W * core.control_dt
                ev.append(np.linalg.norm(vh - c[:, :2].mean(axis=0)))
                ew.append(abs((yaw[t, i] - yaw[t - W, i]) / (W * core.control_dt) - c[:, 2].mean()))
                w += 1
            if ev:
                ev_all.append(np.mean(ev))
                ew_all.append(np.mean(ew))
            walk.append(w * core.control_dt)
        done_eps += n
        if bar is not None:
            bar.update(n)
        env.close()
    if bar is not None:
        bar.close()
    return CommandMetrics(
        episodes,
        falls,
        float(np.mean(ev_all)) if ev_all else float("nan"),
        float(np.mean(ew_all)) if ew_all else float("nan"),
        zin / max(zn, 1),
        float(np.mean(walk)),
    )


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", choices=("scripted", "zero"), default="scripted")
    ap.add_argument("--episodes", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--batch", type=int, default=50)
    ap.add_argument("--seconds", type=float, default=20.0, help="episode length (s)")
    ap.add_argument("--constant", default=None, help="vx,vy,wz held for every episode instead of drawn commands")
    ap.add_argument("--window", type=float, default=1.7, help="velocity averaging window (s)")
    args = ap.parse_args(argv)
    constant = None if args.constant is None else tuple(float(x) for x in args.constant.split(","))
    t0 = time.perf_counter()
    m = run(args.policy, args.episodes, args.seed, args.batch, args.seconds, constant, args.window)
    print(HEADER)
    label = args.policy + ("" if constant is None else f" at {args.constant}")
    print(m.row(label))
    print(
        f"seeds {args.seed}–{args.seed + args.episodes - 1}, {args.seconds:g} s episodes, "
        f"{time.perf_counter() - t0:.0f} s"
    )


if __name__ == "__main__":
    main()
