"""The scripted ZMP walk: generate the reference gait, play it on the simulated Rh-1, report, plot.

    python -m agents.walk [--steps 20] [--turn-deg 0] [--out docs/figures] [--no-turn]

Prints the walking numbers (distance, speed, falls, ZMP inside the support polygon, ZMP and
COG tracking RMS) for a straight walk and, unless ``--no-turn``, a 90° turning walk in 9 steps
(paper Fig. 7), and writes the figures of the paper's Fig. 9 (``zmp_cog.png``: ZMP reference,
actual ZMP, COG and footprints from above) and Fig. 10 (``reaction_forces.png``: left and right
vertical reaction forces against time) for the straight walk.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import dynamics as dyn
from agents.scripted import ScriptedZMPController, WalkMetrics, evaluate_walk
from rh1_env.gait import GaitParams
from rh1_env.gait.footsteps import foot_corners
from rh1_env.gait.reference import ReferenceGait, generate_reference

REPO = Path(__file__).resolve().parents[1]


def play(params: GaitParams) -> tuple[ReferenceGait, dict, WalkMetrics, dict]:
    """Generate, play and evaluate one gait; returns the reference, the log, the metrics, timings."""
    t0 = time.perf_counter()
    ref = generate_reference(params)
    t1 = time.perf_counter()
    sim = dyn.Simulator()
    ctl = ScriptedZMPController(sim, ref)
    ctl.reset_simulator()
    t2 = time.perf_counter()
    log = ctl.run()
    t3 = time.perf_counter()
    timing = {"generate": t1 - t0, "feedforward": t2 - t1, "simulate": t3 - t2, "simulated": float(log["t"][-1])}
    return ref, log, evaluate_walk(ref, log), timing


def plot_zmp_cog(ref: ReferenceGait, log: dict, path: Path) -> None:
    """Paper Fig. 9: ZMP reference, actual ZMP and COG with the footprints, seen from above."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    p = ref.params
    fig, ax = plt.subplots(figsize=(12, 3.6))
    for fs in ref.plan.footsteps:
        c = foot_corners(fs.x, fs.y, fs.yaw, p.foot_length, p.foot_width)
        ax.fill(c[:, 0], c[:, 1], color="0.85" if fs.side == "left" else "0.7", ec="0.4", lw=0.6, zorder=0)
    valid = log["zmp_valid"]
    ax.plot(ref.zmp[:, 0], ref.zmp[:, 1], "k-", lw=1.8, label="ZMP reference")
    ax.plot(log["zmp"][valid, 0], log["zmp"][valid, 1], "r:", lw=1.2, label="ZMP (contact forces)")
    ax.plot(log["com"][:, 0], log["com"][:, 1], "b--", lw=1.2, label="COG")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Rh-1 scripted ZMP walk, seen from above (cf. the paper's Fig. 9)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.42), ncol=3, fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_reaction_forces(log: dict, mass: float, path: Path) -> None:
    """Paper Fig. 10: left and right vertical floor reaction forces against time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(12, 3.6))
    ax.plot(log["t"], log["foot_fz"][:, 0], color="tab:blue", lw=1.0, label="left foot")
    ax.plot(log["t"], log["foot_fz"][:, 1], color="tab:red", lw=1.0, label="right foot")
    ax.axhline(mass * 9.81, color="0.5", ls="--", lw=0.8, label="m g")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("vertical reaction force (N)")
    ax.set_title("Floor reaction forces while walking (cf. the paper's Fig. 10)")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_velocity(log: dict, path: Path, window: float = 1.7) -> None:
    """Commanded against measured velocity of a commanded walk: ``log`` holds ``t`` (T,), ``command``
    and ``velocity`` (T, 3) (vx, vy, ωz, heading frame). The measured values are shown per control
    step (light) and averaged over one stride (``window`` s, two steps: the sway from foot to foot
    averages out)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t, c, v = log["t"], log["command"], log["velocity"]
    w = max(1, round(window / float(np.median(np.diff(t))))) if len(t) > 1 else 1
    kernel = np.ones(w) / w
    fig, axes = plt.subplots(3, 1, figsize=(12, 6.4), sharex=True)
    for j, (ax, name, unit, col) in enumerate(zip(axes, ("vx", "vy", "ωz"), ("m/s", "m/s", "rad/s"),
                                                  ("tab:blue", "tab:green", "tab:red"), strict=True)):
        ax.plot(t, v[:, j], color=col, lw=0.6, alpha=0.3, label=f"measured {name}, per step")
        if len(t) >= w:
            ax.plot(t[w - 1 :], np.convolve(v[:, j], kernel, mode="valid"), color=col, lw=1.6,
                    label=f"measured {name}, {window:g} s mean")
        ax.plot(t, c[:, j], color="k", lw=1.2, ls="--", label=f"commanded {name}")
        ax.set_ylabel(f"{name} ({unit})")
        ax.legend(loc="upper right", fontsize=7, ncol=3)
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title("Rh1Walk-v1, scripted policy: commanded and measured velocity (heading frame)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Play the scripted ZMP walk on the simulated Rh-1 and plot it.")
    ap.add_argument("--steps", type=int, default=20, help="steps of the straight walk (default 20)")
    ap.add_argument("--gait", type=Path, default=None, help="gait YAML (default configs/gait.yaml)")
    ap.add_argument("--out", type=Path, default=REPO / "docs" / "figures", help="folder for the figures")
    ap.add_argument("--no-turn", action="store_true", help="skip the 90° turning walk")
    args = ap.parse_args(argv)
    base = GaitParams.from_yaml(args.gait)
    ref, log, met, timing = play(base.replace(n_steps=args.steps))
    print(f"straight, {args.steps} steps: {met.summary()}")
    print(f"  generated in {timing['generate']:.2f} s (+ feed-forward {timing['feedforward']:.2f} s); "
          f"{timing['simulated']:.1f} s simulated in {timing['simulate']:.2f} s")
    args.out.mkdir(parents=True, exist_ok=True)
    plot_zmp_cog(ref, log, args.out / "zmp_cog.png")
    plot_reaction_forces(log, dyn.rh1_model().total_mass, args.out / "reaction_forces.png")
    print(f"  figures: {args.out / 'zmp_cog.png'}, {args.out / 'reaction_forces.png'}")
    failed = met.fell
    if not args.no_turn:
        _, _, turn, _ = play(base.replace(n_steps=9, turn_per_step=float(np.pi / 18)))
        print(f"turn 90° in 9 steps: {turn.summary()}")
        failed |= turn.fell
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
