"""Commanded walking on Rh1Walk-v1: falls, velocity and yaw-rate tracking, ZMP in the support polygon.

    python -m agents.command_eval --episodes 200 --seed 1000          # the scripted policy, drawn commands
    python -m agents.command_eval --policy zero --episodes 50
    python -m agents.command_eval --constant 0.19,0,0 --seconds 60 --episodes 4
    python -m agents.command_eval --breakdown --episodes 100 --seed 100   # where the velocity error comes from
    python -m agents.command_eval --set push_impulse=18,18 capture_point_gain=1   # env arguments on top

Episodes run ``--batch`` at a time in the native vector env (episode i has seed ``seed + i``).
Metrics, per episode, then averaged over episodes:

- *falls*: episodes terminated before the time limit;
- *velocity error*: |v̄ − v̄_cmd| over the walking time, v̄ the mean COG velocity in the pelvis heading
  frame over one stride window (``--window``; by default two steps of the env's gait, 2 (t_single +
  t_double) = 1.7 s at ``configs/gait.yaml``'s timing, which averages out the sway from foot to foot),
  v̄_cmd the mean command over the same window; walking time = windows whose command is
  non-zero throughout; fallen episodes count until the fall. The *chord* column is the measure of the
  tables before 2026-12-15 (the window's displacement in the heading at mid-window), which counts a
  perfect arc short by sin(ωT/2)/(ωT/2) and the sway of a turning walk (``agents.eval_v1.window_errors``);
- *yaw-rate error*: |Δψ / window − mean ω_cmd| over the same windows;
- *ZMP in support polygon*: share of single-support steps whose measured ZMP lies inside the
  reference's support polygon (the stance foot's rectangle).

``--breakdown``: the velocity error's windows sorted by the time since the last command change (and
whether the walk started from standing), for the robot and for the reference COG itself, each class's
share of the windows and its contribution to the mean: it tells the planner's lag after a change
from what a steady command leaves (the sway seen in a turning frame, a window that is not a whole
stride once steps are shortened). Both velocities are taken in the robot's pelvis heading frame, so a
robot that walks the reference's path with its pelvis turned by δ shows about |v| δ in both columns; the
heading column, the mean |ψ − ψ_ref| over the window, measures that offset. The last column is the share of
the policy's action components beyond the env's bound ±1, where the env clips them: the 0.5 ms from-scratch
policies hold about 70 % of theirs there (hip and waist yaw among them: their pelvis twist), and a joint whose
Gaussian mean sits well beyond the bound gets no gradient from any reward term.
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
    velocity_error_chord: float  # m/s, the measure before 2026-12-15

    def row(self, label: str) -> str:
        return (
            f"| {label} | {self.episodes} | {self.falls} ({100 * self.falls / self.episodes:.1f} %) | "
            f"{self.velocity_error:.4f} | {self.velocity_error_chord:.4f} | {self.yaw_rate_error:.4f} | "
            f"{100 * self.zmp_in_support:.1f} % | {self.walking_seconds:.1f} |"
        )


HEADER = (
    "| controller | episodes | falls | velocity error (m/s) | chord (m/s) | yaw-rate error (rad/s) | "
    "ZMP in support polygon | walking s / episode |\n|---|---|---|---|---|---|---|---|"
)


def run(
    policy: str = "scripted",
    episodes: int = 200,
    seed: int = 1000,
    batch: int = 50,
    seconds: float = 20.0,
    constant: tuple[float, float, float] | None = None,
    window: float | None = None,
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
        episode_mean(r["velocity_error"]),
        episode_mean(r["yaw_rate_error"]),
        float(r["zin"].sum() / max(r["zn"].sum(), 1)),
        float(np.mean(r["walking_s"])),
        episode_mean(r["velocity_error_chord"]),
    )


def episode_mean(x: np.ndarray) -> float:
    """The mean over the episodes with walking time (NaN where none has)."""
    return float(np.nanmean(x)) if np.isfinite(x).any() else float("nan")


BREAKDOWN_BINS = ((0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 5.0), (5.0, np.inf))


def breakdown(
    policy: str = "scripted",
    episodes: int = 100,
    seed: int = 100,
    seconds: float = 20.0,
    window: float | None = None,
    measure: str = "heading",
) -> list[dict]:
    """The velocity error of ``play`` window by window (module doc; ``measure``: ``window_errors``), for the
    robot's COG and the reference's (both in the robot's pelvis heading frame), the mean offset
    |ψ − ψ_ref| of the pelvis heading from the reference's over the window, and the share of the
    policy's action components beyond the env's bound ±1 (clipped there: a Gaussian policy whose mean sits
    beyond it gets no reward gradient on that joint); returns one row per (time-since-change bin, from
    standing) class."""
    from agents.eval_v1 import window_errors
    from agents.policies import make_policy, policy_vector_env
    from rh1_env.command_core import wrap_angle
    from rh1_env.gait.online import RING

    seeds = list(range(seed, seed + episodes))
    n = len(seeds)
    env = policy_vector_env(policy, n, parallel=n > 1)
    pol = make_policy(policy, env)
    obs, _ = env.reset(seed=seeds)
    core, sim, rows = env.core, env.core.sim, np.arange(n)
    steps, W, dt = round(seconds / core.control_dt), round(core.window(window) / core.control_dt), core.control_dt
    com, ref = np.zeros((2, steps + 1, n, 2))
    yaw, cmd, yaw_ref = np.zeros((steps + 1, n)), np.zeros((steps + 1, n, 3)), np.zeros((steps + 1, n))
    sat = np.zeros((steps + 1, n))
    end = np.full(n, steps)
    for t in range(steps + 1):
        if t:
            a = np.asarray(pol(obs))
            sat[t] = (np.abs(a) > 1.0).mean(axis=1)
            obs, _, term, _, _ = env.step(a)
            end[term & (end == steps)] = t
        k = core.sample_index() % RING
        com[t], ref[t] = sim.com()[:, :2], core.gen.rings["com"][rows, k, :2]
        # the twist about z, 2 atan2(q_z, q_w), as eval_v1.play measures heading
        yaw[t], cmd[t] = 2.0 * np.arctan2(sim.q[:, 5], sim.q[:, 6]), core.command
        qr = core.gen.rings["q"][rows, k]
        yaw_ref[t] = 2.0 * np.arctan2(qr[:, 5], qr[:, 6])
    env.close()
    # |ψ − ψ_ref|, the pelvis heading's offset from the reference's, wrapped to [0, π], summed for window means
    off = np.cumsum(np.abs(wrap_angle(yaw - yaw_ref)), axis=0)
    sat = np.cumsum(sat, axis=0)
    yaw = np.unwrap(yaw, axis=0)
    err, since, fromzero, heading, clipped = [], [], [], [], []
    for i in range(n):
        changes = [0, *(t for t in range(1, steps + 1) if np.any(cmd[t, i] != cmd[t - 1, i]))]
        ends, robot, _ = window_errors(com[:, i], yaw[:, i], cmd[:, i], int(end[i]), W, dt, measure)
        _, reference, _ = window_errors(ref[:, i], yaw[:, i], cmd[:, i], int(end[i]), W, dt, measure)
        for t, v in zip(ends, zip(robot, reference, strict=True), strict=True):
            last = max(x for x in changes if x <= t)
            err.append(v)
            heading.append((off[t, i] - off[t - W, i]) / W)
            clipped.append((sat[t, i] - sat[t - W, i]) / W)
            since.append((t - last) * dt)
            fromzero.append(last == 0 or bool(np.all(np.abs(cmd[last - 1, i]) < 1e-12)))
    err, since, fromzero = np.array(err), np.array(since), np.array(fromzero)
    heading, clipped = np.array(heading), np.array(clipped)
    out = [
        {
            "since": "all",
            "from_standing": "",
            "share": 1.0,
            "robot": err[:, 0].mean(),
            "reference": err[:, 1].mean(),
            "contribution": err[:, 0].mean(),
            "heading": heading.mean(),
            "clipped": clipped.mean(),
        }
    ]
    for lo, hi in BREAKDOWN_BINS:
        for z in (False, True):
            m = (since >= lo) & (since < hi) & (fromzero == z)
            if m.any():
                out.append(
                    {
                        "since": f"{lo:g}–{hi:g} s",
                        "from_standing": "yes" if z else "no",
                        "share": m.mean(),
                        "robot": err[m, 0].mean(),
                        "reference": err[m, 1].mean(),
                        "contribution": err[m, 0].sum() / len(err),
                        "heading": heading[m].mean(),
                        "clipped": clipped[m].mean(),
                    }
                )
    return out


def parse_set(items: list[str]) -> dict:
    """``--set NAME=VALUE …`` as Rh1Walk-v1 keyword arguments: a number, or a tuple for ``a,b``; a dotted
    ``NAME.FIELD=VALUE`` sets one field of a mapping argument (``gait_timing.t_single=0.4``)."""
    env_kwargs: dict = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep:
            raise SystemExit(f"--set {item!r}: expected NAME=VALUE")
        try:
            parts = [float(x) for x in value.split(",")]
        except ValueError:
            raise SystemExit(f"--set {item!r}: {name} must be a number or numbers a,b") from None
        val = tuple(parts) if len(parts) > 1 else parts[0]
        outer, dot, field = name.partition(".")
        if dot:
            if not field or not isinstance(env_kwargs.setdefault(outer, {}), dict):
                raise SystemExit(f"--set {item!r}: expected {outer}.FIELD=VALUE")
            env_kwargs[outer][field] = val
        else:
            env_kwargs[name] = val
    return env_kwargs


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default="scripted", help="scripted, scripted:GAINS, zero or a checkpoint (.pt, .zip)")
    ap.add_argument("--episodes", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--batch", type=int, default=50)
    ap.add_argument("--seconds", type=float, default=20.0, help="episode length (s)")
    ap.add_argument("--constant", default=None, help="vx,vy,wz held for every episode instead of drawn commands")
    ap.add_argument(
        "--window",
        type=float,
        default=None,
        help="velocity averaging window (s; default one stride of the env's gait, 1.7 s at configs/gait.yaml's timing)",
    )
    ap.add_argument("--breakdown", action="store_true", help="the velocity error by time since a command change")
    ap.add_argument("--measure", choices=("heading", "chord"), default="heading", help="--breakdown's velocity measure")
    ap.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE", help="Rh1Walk-v1 arguments (a,b for a range)")
    args = ap.parse_args(argv)
    env_kwargs = parse_set(args.set)
    if args.breakdown:
        t0 = time.perf_counter()
        print(
            "| since the last change | from standing | share of windows | robot (m/s) | reference (m/s) | "
            "contribution (m/s) | heading offset (rad) | actions beyond ±1 |\n|---|---|---|---|---|---|---|---|"
        )
        for r in breakdown(args.policy, args.episodes, args.seed, args.seconds, args.window, args.measure):
            print(
                f"| {r['since']} | {r['from_standing']} | {r['share']:.3f} | {r['robot']:.4f} | "
                f"{r['reference']:.4f} | {r['contribution']:.4f} | {r['heading']:.4f} | {r['clipped']:.1%} |"
            )
        print(f"seeds {args.seed}–{args.seed + args.episodes - 1}, {time.perf_counter() - t0:.0f} s")
        return
    constant = None if args.constant is None else tuple(float(x) for x in args.constant.split(","))
    t0 = time.perf_counter()
    m = run(args.policy, args.episodes, args.seed, args.batch, args.seconds, constant, args.window, **env_kwargs)
    print(HEADER)
    label = args.policy + ("" if constant is None else f" at {args.constant}")
    print(m.row(label))
    print(
        f"seeds {args.seed}–{args.seed + args.episodes - 1}, {args.seconds:g} s episodes, "
        f"{time.perf_counter() - t0:.0f} s"
    )


if __name__ == "__main__":
    main()
