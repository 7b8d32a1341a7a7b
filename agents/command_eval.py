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
    """Play ``episodes`` episodes (module doc; ``agents.eval_v1.play`` measures them) and return their metrics."""
    from tqdm import tqdm

    from agents.eval_v1 import play

    seeds = list(range(seed, seed + episodes))
    parts = []
    for i in tqdm(range(0, episodes, batch), desc=f"{policy} on Rh1Walk-v1", unit="batch", disable=not progress):
        parts.append(play(policy, seeds[i : i + batch], seconds, window, command=constant, **env_kwargs))
    r = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    return CommandMetrics(
        episodes,
        int(r["fell"].sum()),
        float(np.nanmean(r["velocity_error"])) if np.isfinite(r["velocity_error"]).any() else float("nan"),
        float(np.nanmean(r["yaw_rate_error"])) if np.isfinite(r["yaw_rate_error"]).any() else float("nan"),
        float(r["zin"].sum() / max(r["zn"].sum(), 1)),
        float(np.mean(r["walking_s"])),
    )


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default="scripted", help="scripted, scripted:GAINS, zero or a checkpoint (.pt, .zip)")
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
