"""Wall-clock time to a policy goal: an rsl_rl run's checkpoints, played at regular marks of its training time.

    python benchmarks/time_to_goal.py runs/rsl_residual_reg [runs/…] --every 5 --episodes 200 --seed 500 \
        --max-falls 0 --max-velocity-error 0.03 [--out docs/curves/time_to_goal.csv] [--plot PNG]

For each run and each mark m = every, 2·every, … minutes of its training (``curve.csv``'s wall clock, which
adds up resumed stages), the last checkpoint saved at or before m (``model_<iteration>.pt``, or the student of
a teacher phase in ``teacher/``, ``agents/teacher.py``; the final model for the last mark) plays
``--episodes`` commanded episodes of Rh1Walk-v1 with seeds ``--seed`` … (the ``commands`` condition of
``rh1 eval``, :func:`agents.eval_v1.evaluate`). The table gives falls and the
velocity error per mark and, per run, the first mark at which the checkpoint meets the goal (at most
``--max-falls`` falls and a velocity error of at most ``--max-velocity-error``): the wall-clock time to the
goal that issue 13's item 3 asks to choose the update settings by. Use tuning seeds here (500–699 by the
convention of ``docs/baselines.md``), never the held-out ones.

    python benchmarks/time_to_goal.py --from-csv A.csv B.csv [--out merged.csv] [--plot PNG]

reads earlier ``--out`` tables instead of playing anything (their runs in order, a run's rows from the last
table that has it) and prints, merges and plots them: a run added later joins the others' figure.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents.train_rsl import saved_checkpoints


def checkpoints_at_marks(run: Path, every: float) -> list[tuple[float, int, int, Path]]:
    """(mark minutes, iteration, env steps, checkpoint) for each mark of ``run``'s training time."""
    rows, saved = saved_checkpoints(run, teacher=True)
    wall = {it: float(r["wall_s"]) for it, r in rows.items()}
    steps = {it: int(float(r["env_steps"])) for it, r in rows.items()}
    end = max(wall.values()) / 60.0
    marks, m = [], every
    while m <= end + 1e-9:
        marks.append(m)
        m += every
    if not marks or marks[-1] < end - 1e-6:
        marks.append(end)
    out = []
    for mark in marks:
        before = [(it, p) for it, p in saved if wall[it] <= 60.0 * mark + 1e-6]
        if before:
            it, p = before[-1]
            out.append((mark, it, steps[it], p))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("runs", type=Path, nargs="*", help="rsl_rl run folders (runs/<name>/)")
    ap.add_argument("--from-csv", type=Path, nargs="+", default=None, help="earlier --out tables to merge")
    ap.add_argument("--every", type=float, default=5.0, help="minutes between marks (default 5)")
    ap.add_argument("--episodes", type=int, default=200)
    ap.add_argument("--seed", type=int, default=500, help="first seed (tuning seeds; default 500)")
    ap.add_argument("--max-falls", type=int, default=0)
    ap.add_argument("--max-velocity-error", type=float, default=0.03, help="m/s")
    ap.add_argument("--out", type=Path, default=None, help="CSV of every row")
    ap.add_argument("--plot", type=Path, default=None, help="PNG: falls and velocity error against minutes")
    args = ap.parse_args(argv)
    if args.every <= 0 or args.episodes < 1:
        ap.error("--every must be > 0 and --episodes ≥ 1")
    if bool(args.runs) == bool(args.from_csv):
        ap.error("give run folders or --from-csv tables (one of the two)")
    table = [] if args.from_csv is None else read_tables(args.from_csv, args)
    for run in args.runs:
        from agents.eval_v1 import evaluate

        reached = None
        for mark, it, steps, ckpt in checkpoints_at_marks(run, args.every):
            (row,) = evaluate({ckpt.name: str(ckpt)}, args.episodes, args.seed, ("commands",), progress=False)
            ok = meets_goal(row.falls, row.velocity_error, args)
            if ok and reached is None:
                reached = mark
            table.append((run.name, mark, it, steps, row.falls, row.velocity_error, row.yaw_rate_error, ok))
            print(
                f"{run.name}: {mark:5.1f} min  iteration {it:6d}  {steps / 1e6:5.1f}M steps  falls "
                f"{row.falls:3d}/{args.episodes}  velocity error {row.velocity_error:.4f}  "
                f"yaw {row.yaw_rate_error:.4f}{'  goal' if ok else ''}",
                flush=True,
            )
        print(f"{run.name}: goal first met at {'—' if reached is None else f'{reached:.1f} min'}")
    seeds = f"{args.seed}–{args.seed + args.episodes - 1}"
    print(
        f"\n| run | minutes | iteration | env steps | falls / {args.episodes} | velocity error (m/s) | "
        f"yaw-rate error (rad/s) | goal |\n|---|---|---|---|---|---|---|---|"
    )
    for name, mark, it, steps, falls, ve, ye, ok in table:
        print(
            f"| {name} | {mark:.1f} | {it} | {steps / 1e6:.1f}M | {falls} | {ve:.4f} | {ye:.4f} | "
            f"{'yes' if ok else ''} |"
        )
    print(f"(commanded episodes, seeds {seeds}; goal: ≤ {args.max_falls} falls, ≤ {args.max_velocity_error} m/s)")
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        with open(args.out, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(
                [
                    "run",
                    "minutes",
                    "iteration",
                    "env_steps",
                    "falls",
                    "episodes",
                    "velocity_error",
                    "yaw_rate_error",
                    "goal",
                    "seeds",
                ]
            )
            for name, mark, it, steps, falls, ve, ye, ok in table:
                w.writerow(
                    [name, round(mark, 2), it, steps, falls, args.episodes, round(ve, 5), round(ye, 5), int(ok), seeds]
                )
    if args.plot is not None:
        plot(table, args.plot, f"{args.episodes} commanded episodes, tuning seeds {seeds}", args)
    return 0


def meets_goal(falls: int, velocity_error: float, args: argparse.Namespace) -> bool:
    """At most ``--max-falls`` falls and a velocity error of at most ``--max-velocity-error``."""
    return falls <= args.max_falls and velocity_error <= args.max_velocity_error


def read_tables(paths: list[Path], args: argparse.Namespace) -> list:
    """The rows of earlier ``--out`` tables (module doc), the goal judged by ``args``' thresholds; sets
    ``args.episodes`` and ``args.seed`` from them and raises ValueError, naming the file, if they were played
    on other episodes than the first table's."""
    runs: dict[str, list] = {}
    seeds = None
    for path in paths:
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
        for r in rows:
            if seeds is None:
                seeds = (r["seeds"], int(r["episodes"]))
            elif (r["seeds"], int(r["episodes"])) != seeds:
                raise ValueError(f"{path}: rows on seeds {r['seeds']} ({r['episodes']} episodes), not {seeds[0]}")
        for name in dict.fromkeys(r["run"] for r in rows):
            runs[name] = [
                (
                    name,
                    float(r["minutes"]),
                    int(r["iteration"]),
                    int(r["env_steps"]),
                    int(r["falls"]),
                    float(r["velocity_error"]),
                    float(r["yaw_rate_error"]),
                    meets_goal(int(r["falls"]), float(r["velocity_error"]), args),
                )
                for r in rows
                if r["run"] == name
            ]
    if seeds is None:
        raise ValueError(f"{paths[0]}: no rows")
    args.episodes = seeds[1]
    args.seed = int(seeds[0].replace("–", "-").split("-")[0])
    return [row for rows in runs.values() for row in rows]


def plot(table: list, out: Path, title: str, args: argparse.Namespace) -> Path:
    """Falls and velocity error of each run's checkpoints against its training minutes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for name in dict.fromkeys(r[0] for r in table):
        rows = [r for r in table if r[0] == name]
        axes[0].plot([r[1] for r in rows], [100.0 * r[4] / args.episodes for r in rows], "o-", label=name)
        axes[1].plot([r[1] for r in rows], [r[5] for r in rows], "o-", label=name)
    axes[0].axhline(100.0 * args.max_falls / args.episodes, color="k", lw=0.8, ls="--")
    axes[1].axhline(args.max_velocity_error, color="k", lw=0.8, ls="--")
    axes[0].set_ylabel("falls (%)")
    axes[1].set_ylabel("velocity error (m/s)")
    axes[1].set_xlabel("wall-clock training time (min), this 2-core machine")
    axes[0].set_title(f"checkpoints played deterministically: {title} (dashed: the goal)", fontsize=9)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


if __name__ == "__main__":
    raise SystemExit(main())
