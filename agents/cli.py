"""The ``rh1`` command: the scripted ZMP walk as a Rerun recording, and replays of policies.

    rh1 demo                       # Rh1Walk-v1 walking a command schedule: runs/demo/episode.rrd + velocity.png
    rh1 demo --sink spawn          # the same, straight into a Rerun viewer
    rh1 demo --fixed-gait          # the scripted controller on one precomputed 20-step gait + the two figures
    rh1 view --policy scripted     # Rh1Walk-v1 episodes of a policy (--env v0 for v0), recorded to runs/view/
    rh1 view --policy runs/ppo/best_model.zip --episodes 3 --seed 7
    rh1 train --trainer rsl_rl --config configs/rsl_rl/residual.yaml   # rsl_rl PPO on Rh1Walk-v1
    rh1 train --config configs/ppo/residual.yaml   # SB3 PPO baseline on Rh1Walk-v0 into runs/residual/
    rh1 train --engine rllib --config configs/rllib/ppo.yaml [--num-env-runners K]   # Ray RLlib PPO on Rh1Walk-v1
    rh1 eval --policy scripted zero runs/rsl_residual/final_model.pt --episodes 200   # Rh1Walk-v1
    rh1 eval --env v0 --ppo agents/pretrained/residual_ppo.zip --episodes 20

``rh1 <command> --help`` lists every option.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np

from agents.policies import make_policy, policy_env_kwargs
from agents.progress import Progress

SINK_HELP = "file: write .rrd files (default); spawn: open a local Rerun viewer; serve: gRPC server + web viewer"


def _demo(args: argparse.Namespace) -> int:
    if not args.fixed_gait:
        return _demo_commands(args)
    import dynamics as dyn
    from agents.scripted import ScriptedZMPController, evaluate_walk
    from agents.walk import plot_reaction_forces, plot_zmp_cog
    from rh1_env.gait import GaitParams
    from rh1_env.gait.reference import generate_reference
    from rh1_env.recorder import EpisodeRecorder, record_controller

    params = GaitParams.from_yaml(args.gait).replace(n_steps=args.steps)
    if args.turn_deg:
        params = params.replace(turn_per_step=float(np.radians(args.turn_deg) / args.steps))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"generating the reference gait ({args.steps} steps, ZMP preview control + whole-body IK) …", flush=True)
    t0 = time.perf_counter()
    ref = generate_reference(params)
    sim = dyn.Simulator()
    ctl = ScriptedZMPController(sim, ref)
    ctl.reset_simulator()
    t1 = time.perf_counter()
    rrd = out / "episode.rrd"
    rec = EpisodeRecorder(
        rrd, sink=args.sink, reference=ref, recording_name="scripted ZMP walk", contact_points=args.contact_points
    )
    log = record_controller(ctl, rec, progress=Progress("simulating"))
    t2 = time.perf_counter()
    where = rec.close()
    met = evaluate_walk(ref, log)
    plot_zmp_cog(ref, log, out / "zmp_cog.png")
    plot_reaction_forces(log, sim.model.total_mass, out / "reaction_forces.png")
    print(f"scripted ZMP walk, {args.steps} steps: {met.summary()}")
    print(f"  {log['t'][-1]:.1f} s simulated in {t2 - t1:.2f} s (gait generated in {t1 - t0:.2f} s)")
    print(f"  figures: {out / 'zmp_cog.png'}, {out / 'reaction_forces.png'}")
    if args.sink == "file":
        print(f"  recording: {where}\n  open it with:  rerun {where}")
    elif args.sink == "serve":
        print(f"  serving at {where} (web viewer started); Ctrl-C to stop")
        _wait()
    return 1 if met.fell else 0


DEMO_SCHEDULE = (  # (start s, vx m/s, vy m/s, ωz rad/s): forward, turn, side-step, stop, walk again
    (0.0, 0.19, 0.0, 0.0),
    (6.0, 0.15, 0.0, 0.3),
    (11.0, 0.0, 0.08, 0.0),
    (15.0, 0.0, 0.0, 0.0),
    (18.0, 0.19, 0.0, 0.0),
)


def _demo_commands(args: argparse.Namespace) -> int:
    """The scripted policy walking a command schedule on Rh1Walk-v1, recorded for Rerun, with a figure of
    the commanded against the measured velocity."""
    import gymnasium as gym

    import rh1_env  # noqa: F401  (registers Rh1Walk-v1)
    from agents.scripted import ScriptedPolicy
    from agents.walk import plot_velocity
    from rh1_env.recorder import EnvRecording

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    steps = round(args.seconds * 50)
    env = gym.make("Rh1Walk-v1", max_episode_steps=steps + 1)
    env.unwrapped.core.footsteps_in_info = True
    rec = EnvRecording(
        out / "episode.rrd" if args.sink == "file" else None, sink=args.sink, contact_points=args.contact_points
    )
    policy = ScriptedPolicy(env)
    schedule = [(round(t0 * 50), c) for t0, *c in DEMO_SCHEDULE]
    obs, info = env.reset(seed=args.seed, options={"command": schedule[0][1]})
    rec.start(env, info)
    log = {"t": [], "command": [], "velocity": []}
    bar = Progress("walking the command schedule")
    fell = False
    t0 = time.perf_counter()
    for k in range(steps):
        for start, c in schedule:
            if k == start and k > 0:
                env.unwrapped.set_command(c)
        obs, r, term, _, info = env.step(policy(obs))
        rec.step(env, r, info)
        log["t"].append(info["time"])
        log["command"].append(info["command"])
        log["velocity"].append(info["velocity"])
        bar(k + 1, steps)
        if term:
            fell = True
            bar(steps, steps)
            break
    wall = time.perf_counter() - t0
    rec.flush()
    log = {k: np.array(v) for k, v in log.items()}
    plot_velocity(log, out / "velocity.png")
    q = env.unwrapped.core.sim.q[0]
    status = f"FELL at {log['t'][-1]:.1f} s" if fell else "no fall"
    print(
        f"scripted policy on Rh1Walk-v1, command schedule (forward, turn, side-step, stop, walk again): "
        f"{status}, at x = {q[0]:.2f} m, y = {q[1]:.2f} m"
    )
    print(f"  {log['t'][-1]:.1f} s simulated in {wall:.2f} s; figure: {out / 'velocity.png'}")
    if args.sink == "file":
        where = rec.written[-1]
        print(f"  recording: {where}\n  open it with:  rerun {where}")
    elif args.sink == "serve":
        _wait()
    return 1 if fell else 0


def _wait() -> None:  # pragma: no cover - interactive
    try:
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        pass


def _view(args: argparse.Namespace) -> int:
    import gymnasium as gym

    import rh1_env  # noqa: F401  (registers Rh1Walk-v0 and v1)
    from rh1_env.recorder import RerunRecorderWrapper

    env = gym.make(f"Rh1Walk-{args.env}", config=args.config, backend=args.backend, **policy_env_kwargs(args.policy))
    path = None if args.sink != "file" else Path(args.out) / "episode_{episode:03d}.rrd"
    env = RerunRecorderWrapper(env, path, sink=args.sink)
    policy = make_policy(args.policy, env, args.seed)
    falls = 0
    for e in range(args.episodes):
        obs, info = env.reset(seed=args.seed + e)
        if hasattr(policy, "reset"):
            policy.reset()
        bar = Progress(f"episode {e}")
        ret, n, limit = 0.0, 0, env.spec.max_episode_steps or 1500
        while True:
            obs, r, term, trunc, info = env.step(policy(obs))
            ret += r
            n += 1
            bar(n, limit)
            if term or trunc:
                bar(limit, limit)
                break
        falls += int(term)
        print(
            f"episode {e} (seed {args.seed + e}): return {ret:.1f}, {n} steps, {'fell' if term else 'no fall'}, "
            f"distance {info['x_position']:.2f} m along x"
        )
    env.close()
    for w in env.written:
        print(f"  recording: {w}" + (f"   (open it with: rerun {w})" if args.sink == "file" else ""))
    if args.sink == "serve":
        _wait()
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="rh1",
        description="Rh-1 humanoid walking: the scripted ZMP walk and policy replays, recorded for Rerun.",
        epilog="Open a recording with `rerun FILE.rrd` (pip install rerun-sdk gives the viewer).",
    )
    sub = ap.add_subparsers(dest="command", required=True)
    d = sub.add_parser(
        "demo",
        help="the scripted walk of a command schedule (or of one fixed gait): a Rerun recording, figures, numbers",
        description="Walk a command schedule (forward at 0.19 m/s, turn, side-step, stop, walk again) on "
        "Rh1Walk-v1 with the scripted policy, or with --fixed-gait one ZMP preview-control gait with the scripted "
        "controller, and record it (headless by default).",
    )
    d.add_argument(
        "--fixed-gait",
        action="store_true",
        help="the scripted ZMP controller on one precomputed gait (v0) instead of the command schedule",
    )
    d.add_argument("--seconds", type=float, default=24.0, help="length of the command schedule (default 24 s)")
    d.add_argument("--seed", type=int, default=0, help="seed of the command demo's reset noise (default 0)")
    d.add_argument("--steps", type=int, default=20, help="--fixed-gait: number of steps (default 20)")
    d.add_argument("--turn-deg", type=float, default=0.0, help="total turn over the walk, degrees (default 0)")
    d.add_argument("--gait", type=Path, default=None, help="gait YAML (default configs/gait.yaml)")
    d.add_argument("--out", type=Path, default=Path("runs/demo"), help="output folder (default runs/demo)")
    d.add_argument("--sink", choices=("file", "spawn", "serve"), default="file", help=SINK_HELP)
    d.add_argument("--contact-points", action="store_true", help="also log the force at every contact point")
    d.set_defaults(run=_demo)
    v = sub.add_parser(
        "view",
        help="replay a policy on Rh1Walk-v1 (or v0) to Rerun",
        description="Run seeded Rh1Walk-v1 (or, with --env v0, Rh1Walk-v0) episodes of a policy and record each to "
        "Rerun.",
    )
    v.add_argument(
        "--policy",
        default="scripted",
        help="zero (reference + PD), scripted (the ZMP stabiliser), random, an rsl_rl .pt or an SB3 .zip checkpoint, "
        "an RLlib checkpoint folder",
    )
    v.add_argument(
        "--env",
        choices=("v1", "v0"),
        default="v1",
        help="Rh1Walk-v1 (velocity commands, default) or Rh1Walk-v0 (one precomputed gait)",
    )
    v.add_argument("--episodes", type=int, default=1, help="number of episodes (default 1)")
    v.add_argument(
        "--backend",
        choices=("ours", "mujoco"),
        default="ours",
        help="the simulator: ours (default) or mujoco (pip install .[mujoco]; docs/sim2sim.md)",
    )
    v.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    v.add_argument("--config", type=Path, default=None, help="env YAML (default configs/env.yaml)")
    v.add_argument("--out", type=Path, default=Path("runs/view"), help="output folder (default runs/view)")
    v.add_argument("--sink", choices=("file", "spawn", "serve"), default="file", help=SINK_HELP)
    v.set_defaults(run=_view)
    t = sub.add_parser(
        "train",
        help="train PPO on the native batched env: rsl_rl on Rh1Walk-v1, or stable-baselines3",
        description="Train PPO from a YAML config: --trainer rsl_rl (configs/rsl_rl/*.yaml, Rh1Walk-v1) or sb3 "
        "(configs/ppo/*.yaml, Rh1Walk-v0); the trainer follows the config's folder unless given. TensorBoard logs, "
        "checkpoints, --resume and a progress bar for both.",
    )
    t.add_argument(
        "--trainer",
        "--engine",
        dest="trainer",
        choices=("rsl_rl", "sb3", "rllib"),
        default=None,
        help="default: from the config's folder (configs/rsl_rl, configs/ppo: sb3, configs/rllib)",
    )
    t.add_argument(
        "--config",
        type=Path,
        default=None,
        help="YAML (default configs/ppo/residual.yaml for sb3, configs/rsl_rl/scratch.yaml for rsl_rl)",
    )
    t.add_argument("--name", default=None, help="run name: runs/<name>/ (default: the config's name)")
    t.add_argument("--out", type=Path, default=Path("runs"), help="parent folder of runs (default runs)")
    t.add_argument("--timesteps", type=int, default=None, help="sb3: override total_timesteps")
    t.add_argument("--iterations", type=int, default=None, help="rsl_rl, rllib: override max_iterations")
    t.add_argument("--seed", type=int, default=None, help="override seed")
    t.add_argument(
        "--minutes",
        type=float,
        default=None,
        help="rsl_rl: override max_minutes (this call's training time, e.g. a resumed run's extra time)",
    )
    t.add_argument(
        "--resume",
        type=Path,
        default=None,
        help="continue from a checkpoint (.zip sb3, .pt rsl_rl, a checkpoint folder rllib)",
    )
    t.add_argument("--num-env-runners", type=int, default=None, help="rllib: override num_env_runners (Ray actors)")
    t.add_argument(
        "--address",
        default=None,
        help="rllib: the Ray cluster to join (auto: the one `ray start` made); default: start a local one",
    )
    t.add_argument("--no-progress", action="store_true", help="no progress bar")
    t.set_defaults(run=_train)
    e = sub.add_parser(
        "eval",
        help="compare controllers on the same seeded episodes: Rh1Walk-v1 (default) or --env v0",
        description="Rh1Walk-v1 (default): agents.eval_v1, controllers on drawn commands, pushes and floors. "
        "--env v0: agents.evaluate, on the precomputed gaits. `rh1 eval --env v0 --help` lists v0's options.",
        add_help=False,
    )
    e.add_argument("--env", choices=("v1", "v0"), default="v1")
    e.set_defaults(run=_eval)
    return ap


def _train(args: argparse.Namespace) -> int:
    folder = args.config.parent.name if args.config is not None else None
    trainer = args.trainer or {"rsl_rl": "rsl_rl", "rllib": "rllib"}.get(folder, "sb3")
    if trainer != "rllib" and (args.num_env_runners is not None or args.address is not None):
        raise SystemExit("--num-env-runners and --address are for --engine rllib")
    if trainer != "rsl_rl" and args.minutes is not None:
        raise SystemExit("--minutes is for --trainer rsl_rl")
    if trainer == "rllib":
        from agents import train_rllib as mod

        if args.timesteps is not None:
            raise SystemExit("--timesteps is for sb3; rllib runs --iterations")
    elif trainer == "rsl_rl":
        from agents import train_rsl as mod

        if args.timesteps is not None:
            raise SystemExit("--timesteps is for sb3; rsl_rl runs --iterations")
    else:
        from agents import train_ppo as mod

        if args.iterations is not None:
            raise SystemExit("--iterations is for rsl_rl; sb3 runs --timesteps")
    if args.config is None:
        args.config = mod.DEFAULT_CONFIG
    return mod.run_from_args(args)


def _eval(args: argparse.Namespace) -> int:
    from agents import eval_v1, evaluate

    mod = eval_v1 if args.env == "v1" else evaluate
    ap = argparse.ArgumentParser(prog=f"rh1 eval --env {args.env}", description=mod.__doc__.strip().splitlines()[0])
    mod.add_arguments(ap)
    return mod.run_from_args(ap.parse_args(args.rest))


def _one_line(exc: BaseException) -> str:
    """An error as one line: an OS error as ``FILE: reason``, newlines folded."""
    if isinstance(exc, OSError) and exc.filename is not None and exc.strerror:
        return f"{exc.filename}: {exc.strerror}"
    return " ".join(str(exc).split("\n"))


def _close_bars() -> None:
    """Close the progress bars still drawn, so that an error starts on its own line."""
    from tqdm import tqdm

    for bar in list(getattr(tqdm, "_instances", ())):
        bar.close()


def main(argv: list[str] | None = None) -> int:
    """``rh1``. A bad input (a config field, a file, an option's value, a missing optional package) ends it
    with one line on stderr, ``rh1 COMMAND: error: …``, and status 1, not a traceback (``RH1_TRACEBACK=1``
    shows the traceback); argparse's own errors (usage, then one line) exit with status 2."""
    args, rest = build_parser().parse_known_args(argv)
    if args.command == "eval":
        args.rest = rest
    elif rest:
        build_parser().parse_args(argv)  # the usual error for unknown arguments
    try:
        for name in ("steps", "episodes"):
            if getattr(args, name, 1) < 1:
                raise SystemExit(f"--{name} must be ≥ 1, got {getattr(args, name)}")
        if args.command == "demo" and not args.seconds > 0:
            raise SystemExit(f"--seconds must be > 0, got {args.seconds:g}")
        return args.run(args)
    except SystemExit as exc:
        if not isinstance(exc.code, str):
            raise
        _close_bars()
        msg = exc.code if exc.code.startswith("rh1 ") else f"rh1 {args.command}: error: {_one_line(exc)}"
        raise SystemExit(msg) from None
    except (ValueError, OSError, ImportError) as exc:
        if os.environ.get("RH1_TRACEBACK"):
            raise
        _close_bars()
        raise SystemExit(f"rh1 {args.command}: error: {_one_line(exc)}") from None


if __name__ == "__main__":
    raise SystemExit(main())
