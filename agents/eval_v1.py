"""``rh1 eval`` on Rh1Walk-v1: every controller on the same seeded episodes with drawn commands, nominal,
under pushes and on random floors, and a push-recovery table.

    rh1 eval --episodes 200 --seed 11000   # scripted, zero and the shipped rsl_residual_e3m2.pt and
                                           # rsl_scratch_fine_e3m2_bound4_mixed_kl25.pt
    rh1 eval --policy scripted --conditions pushes --push-levels 6 10 14 18 22 --episodes 100

Controllers (``--policy``, several): ``scripted`` (the ZMP stabiliser, ``scripted:GAINS`` with other
gains), ``zero`` (the reference with PD and feed-forward), rsl_rl checkpoints (``.pt``, played in the env
settings they were trained with: ``action_mode``, ``residual_scale``, ``feedforward``) and SB3 ones
(``.zip``). Episode i of a condition has seed ``seed + i`` for every controller: the same commands
(redrawn every U(4, 10) s), the same pushes, the same floor.

Conditions (``--conditions``):

- ``commands``: the flat default floor;
- ``pushes``: horizontal pushes on the pelvis of ``--push-impulse`` N·s every ``--push-interval`` s;
- ``floor``: floor stiffness, damping and friction drawn from ``--floor-*`` ranges, one draw per group of
  ``--batch`` episodes (the floor is one per batched simulator), from the seed alone.

``--push-levels J1 J2 …``: instead, the ``pushes`` condition at each impulse J (pushes of exactly J N·s).

``--backend ours mujoco``: every controller and condition on each simulator (``rh1_env.physics``: our
``dynamics.BatchSimulator`` and the MuJoCo backend), the same seeds, one table with a simulator column
(the sim-to-sim table of ``docs/sim2sim.md``).

Per controller, condition and simulator (episodes averaged): falls; velocity error |v̄ − v̄_cmd| (v̄ the mean
COG velocity in the pelvis heading frame over a window of two steps of the gait, 1.7 s at the default
timing, ``CommandCore.window``; ``window_errors``) and yaw-rate
error over the same windows on the walking time (windows with a non-zero command throughout, until a
fall; ``results.csv`` also has ``velocity_error_chord``, the chord measure of the tables before
2026-12-15); the measured ZMP inside the reference's support polygon (stance sole) in single support; ZMP
and COG tracking RMS against the reference (horizontal, while on the floor); energy per metre Σ|τ θ̇| Δt / path
length. Prints a Markdown table (the seeds named) and writes ``results.csv`` and ``results.json``.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import time
from dataclasses import asdict, dataclass
from functools import partial
from pathlib import Path

import numpy as np

from agents.command_eval import episode_mean, parse_set
from rh1_env.gait.online import RING

PUSHES = {"push_impulse": (8.0, 12.0), "push_interval": (2.0, 4.0)}
PRETRAINED = sorted(str(p) for p in (Path(__file__).resolve().parent / "pretrained").glob("rsl_*.pt"))
# the pretrained policies rh1 eval plays by default
SHIPPED = ("rsl_residual_e3m2", "rsl_scratch_fine_e3m2_bound4_mixed_kl25")
DEFAULT_POLICIES = ["scripted", "zero", *(p for p in PRETRAINED if Path(p).stem in SHIPPED)]
FLOOR = {"stiffness": (5.0e4, 2.0e5), "damping": (50.0, 200.0), "friction": (0.5, 1.0)}


@dataclass
class Row:
    controller: str
    condition: str
    seeds: str
    episodes: int
    falls: int
    velocity_error: float  # m/s
    yaw_rate_error: float  # rad/s
    zmp_in_support: float  # fraction of single-support steps
    zmp_rms: float  # m
    com_rms: float  # m
    energy_per_m: float  # J/m
    simulator: str = "ours"  # the physics backend (rh1_env.physics), with its settings where not configs/sim.yaml's
    velocity_error_chord: float = float("nan")  # m/s, the measure before 2026-12-15 (window_errors)

    def markdown(self, simulator: bool = False) -> str:
        sim = f" {self.simulator} |" if simulator else ""
        return (
            f"| {self.controller} | {self.condition} |{sim} {self.seeds} | {self.falls} / {self.episodes} "
            f"({100 * self.falls / self.episodes:.1f} %) | {self.velocity_error:.4f} | {self.yaw_rate_error:.4f} | "
            f"{100 * self.zmp_in_support:.1f} % | {1000 * self.zmp_rms:.1f} | {1000 * self.com_rms:.1f} | "
            f"{self.energy_per_m:.0f} |"
        )


HEADER = (
    "| controller | condition | seeds | falls | velocity error (m/s) | yaw-rate error (rad/s) | "
    "ZMP in support polygon | ZMP RMS (mm) | COG RMS (mm) | energy (J/m) |\n"
    "|---|---|---|---|---|---|---|---|---|---|"
)
HEADER_SIM = HEADER.replace("| condition |", "| condition | simulator |", 1).replace("|---|", "|---|---|", 1)


def _in_heading(d: np.ndarray, h: np.ndarray | float) -> np.ndarray:
    """Horizontal vectors ``d`` (…, 2) in the frame of heading ``h`` (…): R(h)ᵀ d."""
    c, s = np.cos(h), np.sin(h)
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)


def window_errors(
    com: np.ndarray,
    yaw: np.ndarray,
    cmd: np.ndarray,
    end: int,
    W: int,
    dt: float,
    measure: str = "heading",
) -> tuple[list[int], list[float], list[float]]:
    """One robot's velocity and yaw-rate errors over ``W``-step windows (module doc): for every window ending
    at t = W … ``end`` whose command (``cmd`` (T, 3)) is non-zero throughout, |v̄ − mean command| and
    |Δψ / window − mean ω_cmd| (``com`` (T, 2), ``yaw`` (T,) unwrapped); returns the window ends and both errors.

    ``measure``: how v̄ is taken.

    - ``"heading"`` (the default): the mean over the window of the COG velocity in the pelvis heading
      frame, v̄ = Σ_k R(ψ̄_k)ᵀ (c_k − c_{k−1}) / (W dt), ψ̄_k the heading at the middle of step k. The
      command is a velocity in the heading frame, so a robot that follows it exactly, on a straight line
      or on an arc, scores 0, and it is what the ``velocity_mean`` reward term averages.
    - ``"chord"`` (the measure before 2026-12-15): the window's COG displacement, rotated into the heading
      at mid-window, v̄ = R(ψ_mid)ᵀ (c_t − c_{t−W}) / (W dt). On an arc it measures the chord, short of the
      arc by the factor sin(ωT/2) / (ωT/2) (T the window): 0.0058 m/s at 0.3 m/s and 0.4 rad/s, 1.7 s; and
      the foot-to-foot sway of a turning walk does not cancel in it (0.017 m/s for the reference itself
      turning in place at 0.4 rad/s).
    """
    if measure not in ("heading", "chord"):
        raise ValueError(f"measure must be 'heading' or 'chord', got {measure!r}")
    if measure == "heading":
        vh = _in_heading(np.diff(com, axis=0), 0.5 * (yaw[1:] + yaw[:-1]))
        sums = np.concatenate([np.zeros((1, 2)), np.cumsum(vh, axis=0)])
    ends, ev, ew = [], [], []
    for t in range(W, end + 1):
        c = cmd[t - W + 1 : t + 1]
        if np.any(np.all(np.abs(c) < 1e-12, axis=1)):
            continue
        if measure == "heading":
            vbar = (sums[t] - sums[t - W]) / (W * dt)
        else:
            vbar = _in_heading(com[t] - com[t - W], yaw[t - W // 2]) / (W * dt)
        ends.append(t)
        ev.append(float(np.linalg.norm(vbar - c[:, :2].mean(axis=0))))
        ew.append(abs((yaw[t] - yaw[t - W]) / (W * dt) - c[:, 2].mean()))
    return ends, ev, ew


def play(
    spec: str,
    seeds: list[int],
    seconds: float = 20.0,
    window: float | None = None,
    floor: dict | None = None,
    command=None,
    backend: str = "ours",
    **env_kwargs,
) -> dict:
    """One batch: robot i plays the episode of seed ``seeds[i]`` (``command``: (vx, vy, ωz) held for the
    whole episode instead of drawn ones); returns per-episode arrays: ``fell``, the velocity and yaw-rate
    errors (NaN: no walking time), ``walking_s``, ``fall_s`` (the time of the fall, NaN: none) and the sums
    behind the other metrics. ``backend``: the simulator (``rh1_env.physics``)."""
    from agents.policies import make_policy, policy_vector_env

    n = len(seeds)
    # env_kwargs over the policy's own settings (a policy checks them: a mismatch is named)
    env = policy_vector_env(spec, n, parallel=n > 1, backend=backend, **env_kwargs)
    if floor:
        env.core.sim.set_floor(**floor)
    policy = make_policy(spec, env)
    obs, _ = env.reset(seed=list(seeds), options=None if command is None else {"command": np.asarray(command, float)})
    core, sim = env.core, env.core.sim
    steps = round(seconds / core.control_dt)
    W = round(core.window(window) / core.control_dt)
    com = np.zeros((steps + 1, n, 2))
    yaw = np.zeros((steps + 1, n))
    cmd = np.zeros((steps + 1, n, 3))
    alive = np.ones(n, dtype=bool)
    end = np.full(n, steps, dtype=np.int64)
    fallen = np.zeros(n, dtype=bool)
    zin, zn = np.zeros(n), np.zeros(n)
    ez, ec, ne = np.zeros(n), np.zeros(n), np.zeros(n)
    energy, path = np.zeros(n), np.zeros(n)
    rows = np.arange(n)
    p = core.params

    def snap(t: int) -> None:
        q = sim.q
        com[t] = sim.com()[:, :2]
        # heading as the twist about z of the swing-twist split, 2 atan2(q_z, q_w): it equals the ZYX yaw of
        # quaternion_yaw for a level pelvis and differs from it at second order in roll and pitch
        yaw[t] = 2.0 * np.arctan2(q[:, 5], q[:, 6])
        cmd[t] = core.command

    snap(0)
    s = env.observation_structure
    for t in range(1, steps + 1):
        obs, _, term, _, _ = env.step(policy(obs))
        snap(t)
        up = alive & ~term
        k = core.sample_index() % RING
        R = core.gen.rings
        on = obs[:, s["foot_force"]].sum(axis=1) > 0
        zmp = sim.zmp()[:, :2]
        sel = up & on
        ez[sel] += np.sum((zmp[sel] - R["zmp"][rows, k][sel]) ** 2, axis=1)
        ec[up] += np.sum((com[t][up] - R["com"][rows, k][up, :2]) ** 2, axis=1)
        ne[up] += 1
        zn_sel = sel & (R["phase"][rows, k] > 0)
        idx = np.flatnonzero(zn_sel)
        if len(idx):
            st = np.where(R["phase"][idx, k[idx]] == 1, 0, 1)
            f = R["feet"][idx, k[idx], st]  # the stance sole: its rectangle is the support polygon
            d = zmp[idx] - f[:, :2]
            c, sn = np.cos(f[:, 3]), np.sin(f[:, 3])
            lx, ly = c * d[:, 0] + sn * d[:, 1], -sn * d[:, 0] + c * d[:, 1]
            zin[idx] += (np.abs(lx) <= 0.5 * p.foot_length) & (np.abs(ly) <= 0.5 * p.foot_width)
            zn[idx] += 1
        energy[up] += np.sum(np.abs(sim.applied_torque * sim.v[:, 6:]), axis=1)[up] * core.control_dt
        path[up] += np.linalg.norm(com[t][up] - com[t - 1][up], axis=1)
        fell = term & alive
        end[fell] = t
        fallen |= fell
        alive &= ~term
    env.close()
    yaw = np.unwrap(yaw, axis=0)
    ev_ep, ec_ep, ew_ep, walking = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan), np.zeros(n)
    for i in range(n):
        _, ev, ew = window_errors(com[:, i], yaw[:, i], cmd[:, i], int(end[i]), W, core.control_dt)
        _, evc, _ = window_errors(com[:, i], yaw[:, i], cmd[:, i], int(end[i]), W, core.control_dt, "chord")
        if ev:
            ev_ep[i], ec_ep[i], ew_ep[i] = np.mean(ev), np.mean(evc), np.mean(ew)
        walking[i] = len(ev) * core.control_dt
    return {
        "fell": fallen,
        "fall_s": np.where(fallen, end * core.control_dt, np.nan),
        "walking_s": walking,
        "velocity_error": ev_ep,
        "velocity_error_chord": ec_ep,
        "yaw_rate_error": ew_ep,
        "zin": zin,
        "zn": zn,
        "ez": ez,
        "ec": ec,
        "ne": ne,
        "energy": energy,
        "path": path,
    }


def evaluate(
    controllers: dict[str, str],
    episodes: int = 200,
    seed: int = 9000,
    conditions: tuple[str, ...] = ("commands",),
    pushes: dict | None = None,
    floor: dict | None = None,
    batch: int = 50,
    seconds: float = 20.0,
    progress: bool = True,
    backends: tuple[str, ...] = ("ours",),
    env_kwargs: dict | None = None,
) -> list[Row]:
    """Every controller on every condition and simulator (module doc); returns one :class:`Row` each.
    ``env_kwargs``: Rh1Walk-v1 settings for every controller (``--set``), under the condition's."""
    from tqdm import tqdm

    from agents.policies import policy_env_kwargs

    pushes = PUSHES if pushes is None else pushes
    floor = FLOOR if floor is None else floor
    seeds = list(range(seed, seed + episodes))
    chunks = [seeds[i : i + batch] for i in range(0, episodes, batch)]
    bar = tqdm(
        total=len(conditions) * len(controllers) * len(backends) * episodes,
        desc="evaluating",
        unit="episode",
        disable=not progress,
    )
    rows = []
    for cond in conditions:
        kw: dict = {**(env_kwargs or {}), **(dict(pushes) if cond.startswith("pushes") else {})}
        for (name, spec), backend in itertools.product(controllers.items(), backends):
            note = settings_note({**policy_env_kwargs(spec), **kw}.get("sim_config"), backend)
            parts = []
            for chunk in chunks:
                fl = None
                if cond == "floor":  # drawn from the chunk's first seed alone: the same floor for every controller
                    g = np.random.default_rng([chunk[0], 7])
                    fl = {k: float(g.uniform(lo, hi)) for k, (lo, hi) in floor.items()}
                parts.append(play(spec, chunk, seconds, floor=fl, backend=backend, **kw))
                bar.update(len(chunk))
            r = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
            rows.append(
                Row(
                    controller=name,
                    condition=cond,
                    seeds=f"{seed}–{seed + episodes - 1}",
                    episodes=episodes,
                    falls=int(r["fell"].sum()),
                    velocity_error=episode_mean(r["velocity_error"]),
                    yaw_rate_error=episode_mean(r["yaw_rate_error"]),
                    zmp_in_support=float(r["zin"].sum() / max(r["zn"].sum(), 1)),
                    zmp_rms=float(np.sqrt(r["ez"].sum() / max(r["ne"].sum(), 1))),
                    com_rms=float(np.sqrt(r["ec"].sum() / max(r["ne"].sum(), 1))),
                    energy_per_m=float(r["energy"].sum() / max(r["path"].sum(), 1e-9)),
                    simulator=backend + note,
                    velocity_error_chord=episode_mean(r["velocity_error_chord"]),
                )
            )
    bar.close()
    return rows


SIM_SYMBOLS = {
    "stiffness": ("K_f", "N/m"),
    "damping": ("K_d", "N·s/m"),
    "friction": ("μ", ""),
    "tangential_stiffness": ("K_t", "N/m"),
    "tangential_damping": ("D_t", "N·s/m"),
    "limit_frequency": ("stops", "rad/s"),
}


OURS_ONLY = ("tangential_stiffness", "tangential_damping")  # our anchor spring: MuJoCo's friction rows have none


def settings_note(sim_config, backend: str = "ours") -> str:
    """The simulator settings that differ from ``configs/sim.yaml``'s, for a table's simulator column: ``""``
    for none, else e.g. ``" (dt 0.5 ms, K_t 3e+06 N/m, D_t 500 N·s/m)"`` (a policy trained on other settings
    plays on them, :data:`agents.policies.POLICY_ENV`); on ``mujoco`` without the fields it has no use for."""
    from dynamics.simulator import SimConfig

    have, base = SimConfig.load(sim_config), SimConfig.load(None)
    parts = []
    if have.dt != base.dt:
        parts.append(f"dt {have.dt * 1e3:g} ms")
    pairs = [(k, v, asdict(base.floor)[k]) for k, v in asdict(have.floor).items()]
    sim = ("integrator", "max_speed", "limit_frequency", "limit_damping_ratio", "contacts")
    pairs += [(k, getattr(have, k), getattr(base, k)) for k in sim]
    for k, v, b in pairs:
        if v != b and not (backend == "mujoco" and k in OURS_ONLY):
            sym, unit = SIM_SYMBOLS.get(k, (k, ""))
            parts.append(f"{sym} {v:g}{' ' + unit if unit else ''}" if isinstance(v, float) else f"{sym} {v}")
    return f" ({', '.join(parts)})" if parts else ""


def label(spec: str) -> str:
    return Path(spec).stem if spec.endswith((".pt", ".zip")) else spec


def labels(specs: list[str]) -> dict[str, str]:
    """Table label → controller for ``--policy``: a checkpoint's stem, or ``<folder>/<stem>`` where two share a
    stem (two runs' ``final_model.pt``); the same controller twice is a ``ValueError`` naming ``--policy``."""
    if len(set(specs)) < len(specs):
        twice = sorted({s for s in specs if specs.count(s) > 1})
        raise ValueError(f"--policy names {twice} more than once")
    stems = [label(s) for s in specs]
    out = {}
    for s, stem in zip(specs, stems, strict=True):
        key = f"{Path(s).parent.name}/{stem}" if stems.count(stem) > 1 else stem
        if key in out:
            raise ValueError(f"--policy: {out[key]} and {s} would share the label {key!r}; rename one")
        out[key] = s
    return out


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument(
        "--policy",
        nargs="+",
        default=DEFAULT_POLICIES,
        help="controllers: scripted, scripted:GAINS, zero, rsl_rl .pt or SB3 .zip checkpoints "
        f"(default: scripted, zero and agents/pretrained/{', '.join(f'{p}.pt' for p in SHIPPED)})",
    )
    ap.add_argument("--episodes", type=int, default=200, help="episodes per controller and condition (default 200)")
    ap.add_argument("--seed", type=int, default=9000, help="seed of the first episode (default 9000, held out)")
    ap.add_argument("--conditions", nargs="+", choices=("commands", "pushes", "floor"), default=["commands"])
    ap.add_argument("--push-impulse", type=float, nargs=2, default=PUSHES["push_impulse"], metavar=("LO", "HI"))
    ap.add_argument("--push-interval", type=float, nargs=2, default=PUSHES["push_interval"], metavar=("LO", "HI"))
    ap.add_argument(
        "--push-levels",
        type=float,
        nargs="+",
        default=None,
        help="push-recovery table: the pushes condition at each of these impulses (N·s)",
    )
    for k, (lo, hi) in FLOOR.items():
        ap.add_argument(f"--floor-{k}", type=float, nargs=2, default=(lo, hi), metavar=("LO", "HI"))
    ap.add_argument("--seconds", type=float, default=20.0, help="episode length (default 20 s)")
    ap.add_argument("--batch", type=int, default=50, help="episodes played at once (default 50)")
    ap.add_argument(
        "--backend",
        nargs="+",
        choices=("ours", "mujoco"),
        default=["ours"],
        help="simulators, each plays every controller on the same seeds (default ours; "
        "mujoco needs pip install .[mujoco])",
    )
    ap.add_argument("--out", type=Path, default=Path("runs/eval_v1"), help="results folder (default runs/eval_v1)")
    ap.add_argument(
        "--set",
        nargs="*",
        default=[],
        metavar="NAME=VALUE",
        help="Rh1Walk-v1 settings for every controller, e.g. gait_timing.t_single=0.4 "
        "gait_timing.min_t_single=0.4 (a checkpoint trained otherwise refuses them by name)",
    )


def run_from_args(args: argparse.Namespace) -> int:
    if args.episodes < 1 or args.batch < 1:
        raise SystemExit("--episodes and --batch must be ≥ 1")
    if not args.seconds > 0:
        raise SystemExit(f"--seconds must be > 0, got {args.seconds:g}")
    try:
        controllers = labels(list(args.policy))
    except ValueError as e:
        raise SystemExit(str(e)) from None
    backends = tuple(dict.fromkeys(args.backend))
    floor = {k: tuple(getattr(args, f"floor_{k}")) for k in FLOOR}
    env_kwargs = parse_set(args.set)
    t0 = time.perf_counter()
    rows: list[Row] = []
    run = partial(
        evaluate,
        controllers,
        args.episodes,
        args.seed,
        floor=floor,
        batch=args.batch,
        seconds=args.seconds,
        backends=backends,
        env_kwargs=env_kwargs,
    )
    if args.push_levels:
        for J in args.push_levels:
            for r in run(("pushes",), {"push_impulse": (J, J), "push_interval": tuple(args.push_interval)}):
                r.condition = f"pushes {J:g} N·s"
                rows.append(r)
    else:
        rows = run(
            tuple(args.conditions),
            {"push_impulse": tuple(args.push_impulse), "push_interval": tuple(args.push_interval)},
        )
    with_sim = backends != ("ours",) or any(r.simulator != "ours" for r in rows)
    print(HEADER_SIM if with_sim else HEADER)
    for r in rows:
        print(r.markdown(with_sim))
    print(f"{args.seconds:g} s episodes with drawn commands; {time.perf_counter() - t0:.0f} s")
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "results.json", "w") as fh:
        json.dump([asdict(r) for r in rows], fh, indent=1)
    with open(args.out / "results.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(asdict(rows[0])))
        w.writeheader()
        w.writerows(asdict(r) for r in rows)
    print(f"written: {args.out / 'results.csv'}, {args.out / 'results.json'}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m agents.eval_v1", description=__doc__.strip().splitlines()[0])
    add_arguments(ap)
    return run_from_args(ap.parse_args(argv))


if __name__ == "__main__":
    raise SystemExit(main())


__all__ = ["Row", "evaluate", "play", "settings_note"]
