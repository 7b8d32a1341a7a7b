"""The ``rh1`` command: the scripted ZMP walk as a Rerun recording, and replays of policies.

    rh1 demo                       # Rh1Walk-v1 walking a command schedule: runs/demo/episode.rrd + velocity.png
    rh1 demo --sink spawn          # the same, straight into a Rerun viewer
    rh1 demo --fixed-gait          # the scripted controller on one precomputed 20-step gait + the two figures
    rh1 view --policy scripted     # Rh1Walk-v1 episodes of a policy (--env v0 for v0), recorded to runs/view/
    rh1 view --policy runs/ppo/best_model.zip --episodes 3 --seed 7
    rh1 train --config configs/ppo/residual.yaml   # PPO baseline into runs/residual/
    rh1 eval --ppo agents/pretrained/residual_ppo.zip --episodes 20

``rh1 <command> --help`` lists every option.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

SINK_HELP = "file: write .rrd files (default); spawn: open a local Rerun viewer; serve: gRPC server + web viewer"


class Progress:
    """A one-line progress bar on stderr (redrawn at most 10 times a second)."""

    def __init__(self, label: str, stream=sys.stderr, width: int = 30) -> None:
        self.label, self.stream, self.width = label, stream, width
        self.t0 = time.perf_counter()
        self.last = 0.0

    def __call__(self, done: int, total: int) -> None:
        now = time.perf_counter()
        if done < total and now - self.last < 0.1:
            return
        self.last = now
        frac = done / max(total, 1)
        bar = "#" * int(frac * self.width)
        end = "\n" if done >= total else ""
        self.stream.write(f"\r{self.label} [{bar:<{self.width}}] {100 * frac:5.1f} %  {now - self.t0:5.1f} s{end}")
        self.stream.flush()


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
    rec = EnvRecording(out / "episode.rrd" if args.sink == "file" else None, sink=args.sink,
                       contact_points=args.contact_points)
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
    print(f"scripted policy on Rh1Walk-v1, command schedule (forward, turn, side-step, stop, walk again): "
          f"{status}, at x = {q[0]:.2f} m, y = {q[1]:.2f} m")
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


def scripted_gains(spec: str):
    """``"k_com=0.4,k_zmp=0.4,leak=8"`` → ScriptedPolicy's default :class:`ScriptedGains` with those fields
    changed; a bad field or value raises ``ValueError`` naming it."""
    from dataclasses import fields, replace

    from agents.scripted import ScriptedPolicy

    base = ScriptedPolicy.default_gains()
    known = {f.name: f.type for f in fields(base)}
    changes = {}
    for item in filter(None, (x.strip() for x in spec.split(","))):
        key, eq, val = item.partition("=")
        key = key.strip()
        if not eq or key not in known:
            raise ValueError(f"scripted gains: {item!r} is not FIELD=VALUE with FIELD one of {sorted(known)}")
        if known[key] in (bool, "bool"):
            if val.strip().lower() not in ("true", "false"):
                raise ValueError(f"scripted gains: {key} must be true or false, got {val!r}")
            changes[key] = val.strip().lower() == "true"
            continue
        try:
            changes[key] = float(val)
        except ValueError:
            raise ValueError(f"scripted gains: {key} must be a number, got {val!r}") from None
        if not np.isfinite(changes[key]) or changes[key] < 0:
            raise ValueError(f"scripted gains: {key} must be finite and ≥ 0, got {val!r}")
    return replace(base, **changes)


class _SB3Policy:
    """A stable-baselines3 checkpoint (``.zip``) as obs → action, with its ``VecNormalize`` statistics
    (``<stem>_vecnormalize.pkl`` or ``vecnormalize.pkl`` beside it) applied to the observations and,
    if its run config says ``base: scripted``, the scripted controller's action added."""

    def __init__(self, path: Path, env) -> None:
        import pickle

        from stable_baselines3 import PPO

        from agents.scripted import ScriptedPolicy
        from agents.train_ppo import run_config_for

        self.model = PPO.load(path, device="cpu")
        want, have = self.model.observation_space.shape, env.observation_space.shape
        if want != have:
            raise ValueError(
                f"{path}: the policy expects observations of shape {want}, the env gives {have} "
                "(a Rh1Walk-v0 policy needs --env v0)"
            )
        from agents.train_ppo import vecnormalize_path

        stats = vecnormalize_path(path)
        if not stats.exists():
            stats = path.with_name("vecnormalize.pkl")
        self.norm = None
        if stats.exists():
            with open(stats, "rb") as fh:
                vn = pickle.load(fh)
            self.norm = (vn.obs_rms.mean, np.sqrt(vn.obs_rms.var + vn.epsilon), vn.clip_obs)
        cfg = run_config_for(path)
        self.base = ScriptedPolicy(env) if cfg is not None and cfg["base"] == "scripted" else None
        self.gain = 1.0 if cfg is None else float(cfg["policy_gain"])
        self.shift_gain = 0.0 if cfg is None else float(cfg["shift_gain"])
        n_act = env.action_space.shape[0]
        if self.base is not None:
            from agents.train_ppo import policy_outputs

            n_act = policy_outputs(n_act, self.gain, self.shift_gain)
        if self.model.action_space.shape != (n_act,):
            raise ValueError(
                f"{path}: the policy gives actions of shape {self.model.action_space.shape}, its run config "
                f"(base {cfg and cfg['base']}, shift_gain {self.shift_gain:g}) needs ({n_act},)"
            )

    def __call__(self, obs):
        raw = obs
        if self.norm is not None:
            mean, std, clip = self.norm
            obs = np.clip((obs - mean) / std, -clip, clip)
        action, _ = self.model.predict(obs.astype(np.float32), deterministic=True)
        if self.base is not None:
            from agents.train_ppo import residual_action

            action = residual_action(self.base, action, raw, self.gain, self.shift_gain)
        return action

    def reset(self) -> None:
        if self.base is not None:
            self.base.reset()


def make_policy(name: str, env, seed: int = 0):
    """``zero``, ``scripted``, ``random`` or the path of an SB3 checkpoint → a callable obs → action.
    ``scripted:k_com=0.4,k_zmp=0.4,leak=8`` is the scripted controller with other stabiliser gains
    (:class:`agents.scripted.ScriptedGains` fields; the rest keep ScriptedPolicy's defaults)."""
    from agents.scripted import ScriptedPolicy

    if name.startswith("scripted:"):
        return ScriptedPolicy(env, scripted_gains(name.partition(":")[2]))
    if name == "zero":
        return lambda obs: np.zeros(env.action_space.shape, dtype=np.float32)
    if name == "scripted":
        return ScriptedPolicy(env)
    if name == "random":
        rng = np.random.default_rng(seed)
        return lambda obs: rng.uniform(-1.0, 1.0, env.action_space.shape)
    path = Path(name)
    if not path.exists():
        raise SystemExit(
            f"--policy: {name!r} is neither zero, scripted, scripted:GAINS, random nor an existing checkpoint file"
        )
    return _SB3Policy(path, env)


def _view(args: argparse.Namespace) -> int:
    import gymnasium as gym

    import rh1_env  # noqa: F401  (registers Rh1Walk-v0 and v1)
    from rh1_env.recorder import RerunRecorderWrapper

    env = gym.make(f"Rh1Walk-{args.env}", config=args.config)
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
    d.add_argument("--fixed-gait", action="store_true",
                   help="the scripted ZMP controller on one precomputed gait (v0) instead of the command schedule")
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
        help="replay a policy on Rh1Walk-v0 to Rerun",
        description="Run seeded Rh1Walk-v0 episodes of a policy and record each to Rerun.",
    )
    v.add_argument(
        "--policy",
        default="scripted",
        help="zero (reference + PD), scripted (the ZMP stabiliser), random, or an SB3 .zip checkpoint",
    )
    v.add_argument("--env", choices=("v1", "v0"), default="v1",
                   help="Rh1Walk-v1 (velocity commands, default) or Rh1Walk-v0 (one precomputed gait)")
    v.add_argument("--episodes", type=int, default=1, help="number of episodes (default 1)")
    v.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    v.add_argument("--config", type=Path, default=None, help="env YAML (default configs/env.yaml)")
    v.add_argument("--out", type=Path, default=Path("runs/view"), help="output folder (default runs/view)")
    v.add_argument("--sink", choices=("file", "spawn", "serve"), default="file", help=SINK_HELP)
    v.set_defaults(run=_view)
    from agents import evaluate, train_ppo

    t = sub.add_parser(
        "train",
        help="train a PPO baseline (stable-baselines3) on the native batched env",
        description=train_ppo.__doc__.strip().splitlines()[0],
    )
    train_ppo.add_arguments(t)
    t.set_defaults(run=train_ppo.run_from_args)
    e = sub.add_parser(
        "eval",
        help="compare PPO checkpoints, the scripted controller and the zero residual",
        description=evaluate.__doc__.strip().splitlines()[0],
    )
    evaluate.add_arguments(e)
    e.set_defaults(run=evaluate.run_from_args)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if getattr(args, "steps", 1) < 1 or getattr(args, "episodes", 1) < 1:
        raise SystemExit("--steps and --episodes must be ≥ 1")
    return args.run(args)


if __name__ == "__main__":
    raise SystemExit(main())
