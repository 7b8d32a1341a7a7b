"""Evaluation harness: PPO checkpoints, the scripted ZMP controller and the zero-residual reference
player on equal terms, nominal and under disturbances.

    rh1 eval [--ppo CKPT.zip ...] [--episodes 20] [--seed 0] [--push-impulse 8 12] [--scripted-gains K=V,...]
             [--floor-stiffness 5e4 2e5] [--floor-damping 50 200] [--floor-friction 0.5 1.0]
             [--out runs/eval] [--curve RUN_DIR] [--batch 50]

For every condition (``nominal``; ``pushes``: horizontal pushes on the pelvis at random times;
``floor``: K_f, K_d, μ drawn per episode) every controller plays the same seeded episodes (seed
s draws the same reference gait, the same pushes and the same floor for all). Per controller and
condition: mean return (± std), fall rate, distance, forward speed, ZMP inside the planned support
polygon (% of single-support steps), ZMP and COG tracking RMS against the reference, and energy
per metre (Σ|τ θ̇| Δt / distance). Prints a table and writes ``results.csv``, ``results.json``
(and ``episodes.csv``, one row per episode) to ``--out``; ``--curve`` draws a training run's
learning curve from its ``evaluations.npz``.
"""

from __future__ import annotations

import argparse
import csv
import json
from dataclasses import asdict, dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np

import rh1_env  # noqa: F401  (registers Rh1Walk-v0)
from rh1_env.gait.footsteps import points_in_convex_polygon

PUSHES = {"push_impulse": (8.0, 12.0), "push_interval": (2.0, 4.0)}
PRETRAINED = Path(__file__).resolve().parent / "pretrained" / "residual_ppo.zip"
FLOOR = {"stiffness": (5.0e4, 2.0e5), "damping": (50.0, 200.0), "friction": (0.5, 1.0)}


@dataclass
class EpisodeResult:
    controller: str
    condition: str
    seed: int
    ret: float
    steps: int
    fell: bool
    distance: float  # m, pelvis travel in the plane
    speed: float  # m/s
    zmp_in_polygon: float  # fraction of single-support steps (ZMP on the floor)
    zmp_rms: float  # m
    com_rms: float  # m
    energy_per_m: float  # J/m
    pushes: int


def run_episodes(venv, policy, seeds, controller: str, condition: str) -> list[EpisodeResult]:
    """One seeded episode per robot of the native vector env ``venv`` (``len(seeds)`` robots), all
    played by ``policy`` (batched obs → action) in one batch, with the measurements the table
    needs. Robot i gives the numbers of a single env reset with ``seeds[i]``."""
    core = venv.core
    sim = core.sim
    N = venv.num_envs
    if len(seeds) != N:
        raise ValueError(f"seeds: {len(seeds)} for a vector env of {N} robots")
    obs, _ = venv.reset(seed=[int(s) for s in seeds])
    if hasattr(policy, "reset"):
        policy.reset()
    refs = [g.ref for g in core.gaits]
    q0 = sim.q[:, :2].copy()
    shape = venv.action_space.shape
    alive = np.ones(N, dtype=bool)
    ret, steps, energy = np.zeros(N), np.zeros(N, dtype=np.int64), np.zeros(N)
    e_zmp: list[list[float]] = [[] for _ in range(N)]
    e_com: list[list[float]] = [[] for _ in range(N)]
    inside, single = np.zeros(N, dtype=np.int64), np.zeros(N, dtype=np.int64)
    fell, dist, pushes = np.zeros(N, dtype=bool), np.zeros(N), np.zeros(N, dtype=np.int64)
    dt = venv.dt
    while alive.any():
        obs, r, term, trunc, info = venv.step(np.broadcast_to(policy(obs), shape))
        rows = np.flatnonzero(alive)
        ret[rows] += r[rows]
        steps[rows] += 1
        power = np.abs(sim.applied_torque * sim.v[:, 6:])
        com, contact, zmp = sim.com(), sim.in_contact(), sim.zmp()
        for i in rows:
            ref = refs[i]
            energy[i] += float(power[i].sum()) * dt
            k = ref.index(info["time"][i])
            e_com[i].append(np.sum((com[i, :2] - ref.com[k, :2]) ** 2))
            if contact[i]:
                z = zmp[i, :2]
                e_zmp[i].append(np.sum((z - ref.zmp[k]) ** 2))
                if ref.phase[k] != 0:
                    single[i] += 1
                    poly = ref.support_polygon(k)
                    inside[i] += int(len(poly) >= 3 and bool(points_in_convex_polygon(z[None], poly)[0]))
        done = rows[(term | trunc)[rows]]
        fell[done] = term[done]
        for i in done:  # one row at a time: the 1-D norm, bit for bit that of a single env
            dist[i] = np.linalg.norm(sim.q[i, :2] - q0[i])
        pushes[done] = info["pushes"][done]
        alive[done] = False
    return [
        EpisodeResult(
            controller,
            condition,
            int(seeds[i]),
            float(ret[i]),
            int(steps[i]),
            bool(fell[i]),
            float(dist[i]),
            float(dist[i] / (steps[i] * dt)),
            float(inside[i] / max(single[i], 1)),
            float(np.sqrt(np.mean(e_zmp[i]))) if e_zmp[i] else float("nan"),
            float(np.sqrt(np.mean(e_com[i]))),
            float(energy[i] / max(dist[i], 1e-3)),
            int(pushes[i]),
        )
        for i in range(N)
    ]


def evaluate(
    controllers: dict[str, str],
    episodes: int = 20,
    seed: int = 0,
    pushes: dict | None = None,
    floor: dict | None = None,
    conditions: tuple[str, ...] = ("nominal", "pushes", "floor"),
    env_kwargs: dict | None = None,
    progress=None,
    batch: int = 50,
) -> list[EpisodeResult]:
    """Every controller (name → ``zero`` | ``scripted`` | ``scripted:GAINS`` | checkpoint path) on
    every condition. Episodes run ``batch`` at a time in the native vector env; the ``floor``
    condition, whose floor differs per episode, one at a time. The scripted and zero-residual
    numbers are those of one episode at a time, bit for bit; a PPO policy's differ in the 8th
    digit (torch's batched matrix products), and are bit for bit the same for the same batch."""
    from agents.policies import make_policy
    from rh1_env.vector_env import Rh1WalkVectorEnv

    if batch < 1:
        raise ValueError(f"batch must be ≥ 1, got {batch}")
    pushes = PUSHES if pushes is None else pushes
    floor = FLOOR if floor is None else floor
    out: list[EpisodeResult] = []
    total = len(conditions) * len(controllers) * episodes
    for cond in conditions:
        kw = dict(env_kwargs or {})
        if cond == "pushes":
            kw.update(pushes)
        env = gym.make("Rh1Walk-v0", **kw)  # for the policies' spaces and config
        seeds = [seed + e for e in range(episodes)]
        if cond == "floor":
            chunks = [[s] for s in seeds]
        else:
            chunks = [seeds[i : i + batch] for i in range(0, episodes, batch)]
        venvs = {n: Rh1WalkVectorEnv(n, **kw) for n in sorted({len(c) for c in chunks})}
        nominal_floor = {k: getattr(next(iter(venvs.values())).core.sim.floor, k) for k in floor}  # one config
        for name, spec in controllers.items():
            policy = make_policy(spec, env, seed)
            for chunk in chunks:
                venv = venvs[len(chunk)]
                fl = nominal_floor
                if cond == "floor":  # drawn from the seed alone: the same floor for every controller
                    g = np.random.default_rng([chunk[0], 7])
                    fl = {k: float(g.uniform(lo, hi)) for k, (lo, hi) in floor.items()}
                venv.core.sim.set_floor(**fl)
                out.extend(run_episodes(venv, policy, chunk, name, cond))
                if progress is not None:
                    progress(len(out), total)
        env.close()
        for v in venvs.values():
            v.close()
    return out


def summarize(results: list[EpisodeResult]) -> list[dict]:
    rows = []
    keys = sorted({(r.condition, r.controller) for r in results}, key=lambda x: (x[0], x[1]))
    order = {"nominal": 0, "pushes": 1, "floor": 2}
    for cond, ctrl in sorted(keys, key=lambda x: (order.get(x[0], 9), x[1])):
        rs = [r for r in results if r.condition == cond and r.controller == ctrl]
        rows.append(
            {
                "condition": cond,
                "controller": ctrl,
                "episodes": len(rs),
                "return": float(np.mean([r.ret for r in rs])),
                "return_std": float(np.std([r.ret for r in rs])),
                "fall_rate": float(np.mean([r.fell for r in rs])),
                "distance_m": float(np.mean([r.distance for r in rs])),
                "speed_m_s": float(np.mean([r.speed for r in rs])),
                "zmp_in_polygon": float(np.mean([r.zmp_in_polygon for r in rs])),
                "zmp_rms_cm": 100 * float(np.nanmean([r.zmp_rms for r in rs])),
                "com_rms_cm": 100 * float(np.mean([r.com_rms for r in rs])),
                "energy_J_per_m": float(np.mean([r.energy_per_m for r in rs])),
            }
        )
    return rows


def table(rows: list[dict]) -> str:
    head = (
        f"{'condition':<9} {'controller':<22} {'return':>15} {'falls':>6} {'dist m':>7} {'m/s':>6} "
        f"{'ZMP in SP':>9} {'ZMP cm':>7} {'COG cm':>7} {'J/m':>7}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r['condition']:<9} {r['controller']:<22} {r['return']:>8.0f} ± {r['return_std']:<4.0f} "
            f"{100 * r['fall_rate']:>5.1f}% {r['distance_m']:>7.2f} {r['speed_m_s']:>6.3f} "
            f"{100 * r['zmp_in_polygon']:>8.1f}% {r['zmp_rms_cm']:>7.2f} {r['com_rms_cm']:>7.2f} "
            f"{r['energy_J_per_m']:>7.0f}"
        )
    return "\n".join(lines)


def write(results: list[EpisodeResult], rows: list[dict], out: str | Path) -> Path:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "results.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(out / "episodes.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(asdict(results[0])))
        w.writeheader()
        w.writerows(asdict(r) for r in results)
    with open(out / "results.json", "w") as fh:
        json.dump({"summary": rows, "episodes": [asdict(r) for r in results]}, fh, indent=1)
    return out


def ppo_label(path: Path, taken: dict | set = ()) -> str:
    """A table label (≤ 22 characters) for a checkpoint: ``PPO pretrained``, ``PPO <run>/<model>``,
    or ``PPO <run> 1.50M`` for a ``CheckpointCallback`` file; made unique against ``taken``."""
    import re

    path = Path(path)
    m = re.fullmatch(r"rl_model_(\d+)_steps", path.stem)
    if path.resolve() == PRETRAINED.resolve():
        label = "PPO pretrained"
    elif m:
        steps = f" {int(m.group(1)) / 1e6:.2f}M"
        label = f"PPO {path.parent.parent.name[: 18 - len(steps)]}{steps}"
    else:
        label = f"PPO {path.parent.name}/{path.stem}"[:22]
    out, k = label, 2
    while out in taken:
        out = f"{label[: 22 - len(str(k)) - 1]}#{k}"
        k += 1
    return out


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument(
        "--ppo",
        type=Path,
        nargs="*",
        default=None,
        help="PPO checkpoint(s) (.zip, statistics beside; default: agents/pretrained/residual_ppo.zip)",
    )
    ap.add_argument("--no-baselines", action="store_true", help="skip the scripted and zero-residual controllers")
    ap.add_argument(
        "--scripted-gains",
        nargs="*",
        default=[],
        metavar="K=V,...",
        help="also the scripted controller with these stabiliser gains, e.g. k_com=0.4,k_zmp=0.4,leak=8",
    )
    ap.add_argument("--episodes", type=int, default=20, help="episodes per controller and condition (default 20)")
    ap.add_argument("--seed", type=int, default=0, help="first episode seed (default 0)")
    ap.add_argument(
        "--conditions",
        nargs="+",
        default=["nominal", "pushes", "floor"],
        choices=["nominal", "pushes", "floor"],
        help="which conditions (default all three)",
    )
    ap.add_argument(
        "--push-impulse",
        type=float,
        nargs=2,
        default=PUSHES["push_impulse"],
        metavar=("LO", "HI"),
        help="push impulse range, N·s (default 8 12)",
    )
    ap.add_argument(
        "--push-interval",
        type=float,
        nargs=2,
        default=PUSHES["push_interval"],
        metavar=("LO", "HI"),
        help="seconds between pushes (default 2 4)",
    )
    for k, (lo, hi) in FLOOR.items():
        ap.add_argument(
            f"--floor-{k}",
            type=float,
            nargs=2,
            default=(lo, hi),
            metavar=("LO", "HI"),
            help=f"floor {k} range of the floor condition (default {lo:g} {hi:g})",
        )
    ap.add_argument(
        "--out", type=Path, default=Path("runs/eval"), help="folder for results.csv/json (default runs/eval)"
    )
    ap.add_argument("--curve", type=Path, default=None, help="a training run folder: draw its learning curve too")
    ap.add_argument(
        "--batch",
        type=int,
        default=50,
        help="episodes played at once in the native vector env (default 50); the scripted and zero-residual "
        "numbers do not depend on it, a PPO policy's differ in the 8th digit (torch's batched products)",
    )


def run_from_args(args: argparse.Namespace) -> int:
    from agents.policies import scripted_gains
    from agents.progress import Progress
    from agents.train_ppo import learning_curve

    controllers = {} if args.no_baselines else {"scripted ZMP": "scripted", "zero residual": "zero"}
    for i, spec in enumerate(args.scripted_gains):
        scripted_gains(spec)  # a bad field fails here, before any episode
        controllers[f"scripted gains {i + 1}"] = f"scripted:{spec}"
        print(f"scripted gains {i + 1}: {spec}")
    ppo = ([PRETRAINED] if PRETRAINED.exists() else []) if args.ppo is None else args.ppo
    for p in ppo:
        controllers[ppo_label(p, controllers)] = str(p)
    if not controllers:
        raise SystemExit("nothing to evaluate: give --ppo or drop --no-baselines")
    results = evaluate(
        controllers,
        args.episodes,
        args.seed,
        pushes={"push_impulse": tuple(args.push_impulse), "push_interval": tuple(args.push_interval)},
        floor={k: tuple(getattr(args, f"floor_{k}")) for k in FLOOR},
        conditions=tuple(args.conditions),
        progress=Progress("evaluating"),
        batch=args.batch,
    )
    rows = summarize(results)
    print(table(rows))
    out = write(results, rows, args.out)
    print(f"\nwritten: {out / 'results.csv'}, {out / 'results.json'}, {out / 'episodes.csv'}")
    if args.curve is not None:
        print(f"learning curve: {learning_curve(args.curve, out / 'learning_curve.png')}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m agents.evaluate``: the Rh1Walk-v0 evaluation (``rh1 eval --env v0``)."""
    ap = argparse.ArgumentParser(prog="python -m agents.evaluate", description=__doc__.strip().splitlines()[0])
    add_arguments(ap)
    return run_from_args(ap.parse_args(argv))


if __name__ == "__main__":
    raise SystemExit(main())
