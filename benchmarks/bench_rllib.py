"""RLlib PPO (new API stack) against the single-process trainer (rsl_rl), env steps per second with learning,
on the same update settings, in one run; and where RLlib's time goes per env step.

    python benchmarks/bench_rllib.py [--envs 64] [--rollout 32] [--epochs 5] [--minibatches 4] [--iters 10]

Settings (defaults = ``configs/rllib/ppo.yaml`` = ``configs/rsl_rl/scratch.yaml``): ``--envs`` robots and
``--rollout`` steps per robot per update (2048 samples per update), ``--epochs`` passes in ``--minibatches``
minibatches, an MLP of ``--hidden`` units (actor and critic each), torch with ``--threads`` threads for the
learner. Rows:

- *env alone*: the native batched Rh1Walk-v1 with random actions, ``--threads`` numba threads and with one;
- *rsl_rl PPO*: ``benchmarks/bench_train.py``'s row (``RslRlVecEnv``, the single-process trainer);
- *RLlib PPO*: ``agents.train_rllib`` as ``rh1 train --engine rllib`` runs it (its env runners are
  ``agents.rllib_runner.NativeEnvRunner``), on a local Ray cluster, with 0 env runners (the driver samples),
  1 env runner and 2 env runners sharing the same batch (each ``--envs``/2 robots);
- the defaults switched off one at a time: RLlib's own ``SingleAgentEnvRunner`` (``sampler: rllib``) with
  0, 1 and 2 env runners; 2 env runners of ``--envs`` robots each (twice the batch); 1 env runner with
  ``--envs``/4 robots (a 4× longer rollout, the same batch); RLlib's runner with the env's info dict (no
  ``LeanInfo``);
- *sampler alone* (``sample`` of an env runner in this process, no update; ``--threads`` threads and one;
  ours and RLlib's) and RLlib PPO on an instant env of the same spaces (0 env runners): the parts of a step.

This machine's speed drifts (other tenants: rsl_rl's rate has moved 2× between two measurements minutes
apart), so the PPO rows run in ``--repeats`` rounds, each with its own rsl_rl measurement first; a row's
ratio is the median over rounds of its rate / its round's rsl_rl rate. Every PPO rate counts the iterations
after the first (warm-up). Each PPO row's iterations are also split by PPO's ``training_step`` calls
(sampling with the hand-over of the episodes, learner update, weight sync, the rest), per env step: where
env runners lose what the driver's own sampling does not. The closing line splits one env step (µs): on
one core physics and reference (env alone) and what each sampler adds to it (sampler alone − env alone),
and the learner's share (1/rate of PPO with 0 env runners − 1/rate of the sampler alone, same threads):
the numbers ``docs/scaling.md`` projects from.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.bench_train import ENV, env_alone, rsl_rate


def _full_info_env(env_config: dict):
    """The env creator of ``agents.train_rllib`` without ``LeanInfo`` (the env's 20 info keys go to RLlib)."""
    from agents.train_rllib import make_vector_env

    return make_vector_env(env_config).env


def _instant_env(env_config: dict):
    """An env of Rh1Walk-v1's spaces that costs nothing (constant observations, reward 1, never done): RLlib's
    PPO on it is its learner and sampler bookkeeping alone."""
    from gymnasium import spaces
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space

    n = int(env_config["num_envs"])

    class Instant(VectorEnv):
        def __init__(self) -> None:
            self.num_envs = n
            self.metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}
            self.single_observation_space = spaces.Box(-np.inf, np.inf, (105,), np.float32)
            self.single_action_space = spaces.Box(-1.0, 1.0, (21,), np.float32)
            self.observation_space = batch_space(self.single_observation_space, n)
            self.action_space = batch_space(self.single_action_space, n)
            self.obs = np.zeros((n, 105), np.float32)
            self.rew, self.done = np.ones(n), np.zeros(n, bool)

        def reset(self, *, seed=None, options=None):
            return self.obs, {}

        def step(self, actions):
            return self.obs, self.rew, self.done, self.done, {}

    from agents.train_rllib import _lean_info_class

    return _lean_info_class()(Instant(), 0)  # what NativeEnvRunner samples (LeanInfo over the vector env)


def rllib_config(
    args, runners: int, envs: int, rollout: int, cpus: int, env: str | None = None, sampler: str = "native"
):
    from agents.train_rllib import build_config, load_config

    cfg = load_config(
        {
            "seed": 0,
            "sampler": sampler,
            "num_env_runners": runners,
            "envs_per_runner": envs,
            "rollout_fragment_length": rollout,
            "cpus_per_env_runner": cpus,
            "torch_threads": args.threads,
            "env": dict(ENV),
            "ppo": {"num_epochs": args.epochs, "num_minibatches": args.minibatches, "entropy_coeff": 0.0},
            "model": {"fcnet_hiddens": list(args.hidden), "fcnet_activation": "elu"},
        }
    )
    conf = build_config(cfg)
    if env is not None:
        from ray.tune.registry import register_env

        register_env(env, {"rh1_full_info": _full_info_env, "rh1_instant": _instant_env}[env])
        conf.environment(env=env)
    return conf


SPLIT = ("sampling", "learner update", "weight sync", "the rest")  # rllib_rate's parts of an iteration


def rllib_rate(
    args,
    runners: int,
    envs: int,
    rollout: int,
    cpus: int,
    env: str | None = None,
    sampler: str = "native",
    split: dict | None = None,
) -> float:
    """Env steps/s of RLlib PPO with learning (iterations after the first). ``split``: filled with the wall
    time per env step (µs) of PPO's ``training_step`` parts (``SPLIT``), timed around its calls: sampling
    (``synchronous_parallel_sample``: the runners' ``sample()`` and the hand-over of their episodes), the
    learner update (learner connectors, GAE, the epochs), the weight sync to the runners, and the rest of
    ``Algorithm.train`` (metrics, connector-state sync)."""
    import ray.rllib.algorithms.ppo.ppo as ppo_mod

    from agents.train_rllib import metrics

    algo = rllib_config(args, runners, envs, rollout, cpus, env, sampler).build_algo()
    sample0 = ppo_mod.synchronous_parallel_sample
    try:
        steps0 = metrics(algo.train())["env_steps"]  # warm-up
        timed = {
            "sampling": _Timed(sample0),
            "learner update": _Timed(algo.learner_group.update),
            "weight sync": _Timed(algo.env_runner_group.sync_weights),
        }
        ppo_mod.synchronous_parallel_sample = timed["sampling"]
        algo.learner_group.update = timed["learner update"]
        algo.env_runner_group.sync_weights = timed["weight sync"]
        t0 = time.perf_counter()
        for _ in range(args.iters):
            r = algo.train()
        wall = time.perf_counter() - t0
        steps = metrics(r)["env_steps"] - steps0
        if split is not None:
            split.update({k: 1e6 * t.seconds / steps for k, t in timed.items()})
            split["the rest"] = 1e6 * wall / steps - sum(split.values())
        return steps / wall
    finally:
        ppo_mod.synchronous_parallel_sample = sample0
        algo.stop()


class _Timed:
    """A callable that adds up its wall time (the rest of its attributes pass through)."""

    def __init__(self, fn) -> None:
        self.fn, self.seconds = fn, 0.0

    def __call__(self, *a, **k):
        t = time.perf_counter()
        try:
            return self.fn(*a, **k)
        finally:
            self.seconds += time.perf_counter() - t

    def __getattr__(self, name: str):
        return getattr(self.fn, name)


def rllib_sampling_rate(args, envs: int, rollout: int, threads: int, sampler: str = "native") -> tuple[float, dict]:
    """Env steps/s of an RLlib env runner's sampling alone (``sample`` in this process, no update), with
    ``threads`` numba and torch threads; and the parts of its step, timed around its calls (µs per
    robot-step). ``sampler``: ``native`` (``NativeEnvRunner``) or ``rllib`` (``SingleAgentEnvRunner``)."""
    one = argparse.Namespace(**{**vars(args), "threads": threads})
    algo = rllib_config(one, 0, envs, rollout, threads, sampler=sampler).build_algo()
    try:
        er = algo.env_runner
        er.sample()
        if sampler == "native":
            parts = {
                "env.step (physics, reference, reward)": _Timed(er._native.step),
                "module forward (torch)": _Timed(er.module.forward_exploration),
            }
            er._native.step, er.module.forward_exploration = parts.values()
        else:
            parts = {
                "env.step (physics, reference, reward)": _Timed(er.env.env.step),
                "module forward (torch)": _Timed(er.module.forward_exploration),
                "env-to-module connectors": _Timed(er._env_to_module),
                "module-to-env connectors (sample, unbatch, clip)": _Timed(er._module_to_env),
            }
            er.env.env.step, er.module.forward_exploration, er._env_to_module, er._module_to_env = parts.values()
        t0 = time.perf_counter()
        steps = 0
        for _ in range(args.iters):
            steps += sum(len(e) for e in er.sample())
        wall = time.perf_counter() - t0
    finally:
        algo.stop()
    out = {k: 1e6 * t.seconds / steps for k, t in parts.items()}
    rest = "sampling, arrays and episode chunks" if sampler == "native" else "episode bookkeeping and the rest"
    out[rest] = 1e6 * wall / steps - sum(out.values())
    return steps / wall, out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("--envs", type=int, default=64)
    ap.add_argument("--rollout", type=int, default=32)
    ap.add_argument("--epochs", type=int, default=5)
    ap.add_argument("--minibatches", type=int, default=4)
    ap.add_argument("--hidden", type=int, nargs="+", default=[256, 128])
    ap.add_argument("--threads", type=int, default=2, help="torch threads (learner), numba threads (env)")
    ap.add_argument("--iters", type=int, default=10, help="PPO updates timed per row")
    ap.add_argument("--repeats", type=int, default=3, help="rounds of the PPO rows, each with its own rsl_rl rate")
    ap.add_argument("--skip-ablations", action="store_true", help="only the rows of 0, 1, 2 env runners")
    args = ap.parse_args(argv)
    if args.repeats < 1 or args.iters < 1:
        ap.error("--repeats and --iters must be ≥ 1")
    import numba
    import ray
    import torch

    from agents.train_rllib import init_ray

    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    n, T = args.envs, args.rollout
    print(
        f"{n} robots × {T} steps = {n * T} samples per update, {args.epochs} epochs × {args.minibatches} "
        f"minibatches, MLP {args.hidden}, torch {torch.__version__} ({args.threads} threads), ray {ray.__version__}, "
        f"{os.cpu_count()} cores, {args.repeats} rounds"
    )
    numba.set_num_threads(args.threads)
    env_rate = env_alone(n, 300)
    numba.set_num_threads(1)
    env_1 = env_alone(n, 300)
    numba.set_num_threads(args.threads)
    from rh1_env.rsl_rl_env import RslRlVecEnv

    runs = [
        (f"RLlib PPO, 0 env runners (the driver samples {n} robots)", 0, n, T, args.threads, None),
        (f"RLlib PPO, 1 env runner × {n} robots", 1, n, T, args.threads, None),
        (f"RLlib PPO, 2 env runners × {n // 2} robots (the same batch)", 2, n // 2, T, 1, None),
    ]
    stock = "default off: RLlib's SingleAgentEnvRunner"
    if not args.skip_ablations:
        runs += [
            (f"{stock}, 0 env runners × {n} robots", 0, n, T, args.threads, None, "rllib"),
            (f"{stock}, 1 env runner × {n} robots", 1, n, T, args.threads, None, "rllib"),
            (f"{stock}, 2 env runners × {n // 2} robots", 2, n // 2, T, 1, None, "rllib"),
            (f"RLlib PPO, 2 env runners × {n} robots (2× the batch)", 2, n, T, 1, None),
            (
                f"default off: 1 env runner × {n // 4} robots, {4 * T} steps (the same batch)",
                1,
                n // 4,
                4 * T,
                args.threads,
                None,
            ),
            (
                f"{stock}, 1 env runner × {n} robots, the env's info kept (no LeanInfo)",
                1,
                n,
                T,
                args.threads,
                "rh1_full_info",
                "rllib",
            ),
        ]
    # this machine's speed drifts by up to 2x within minutes (other tenants): every round measures rsl_rl and
    # then each RLlib row, and each row's ratio is taken to its own round's rsl_rl rate; medians over rounds
    rsl_rates: list[float] = []
    rates: dict[str, list[float]] = {r[0]: [] for r in runs}
    splits: dict[str, list[dict]] = {r[0]: [] for r in runs}
    init_ray(None, num_cpus=max(os.cpu_count() or 1, 2 * args.threads + 1))
    try:
        for _ in range(args.repeats):
            torch.set_num_threads(args.threads)
            rsl_rates.append(rsl_rate(RslRlVecEnv(n, seed=0, **ENV), args, args.iters))
            for name, k, envs, rollout, cpus, env, *smp in runs:
                split: dict = {}
                rates[name].append(rllib_rate(args, k, envs, rollout, cpus, env, *smp, split=split))
                splits[name].append(split)
        sampler, _ = rllib_sampling_rate(args, n, T, args.threads)
        sampler_1, parts = rllib_sampling_rate(args, n, T, 1)
        stock_1, stock_parts = rllib_sampling_rate(args, n, T, 1, "rllib")
        learner = rllib_rate(args, 0, n, T, args.threads, "rh1_instant")
        torch.set_num_threads(args.threads)
    finally:
        ray.shutdown()
    med = float(np.median(rsl_rates))
    once = [
        (f"env alone (native Rh1Walk-v1, {n} robots, {args.threads} threads)", env_rate),
        (f"env alone ({n} robots, 1 thread)", env_1),
        (f"RLlib sampler alone ({n} robots, in this process, no update, {args.threads} threads)", sampler),
        (f"RLlib sampler alone ({n} robots, 1 thread)", sampler_1),
        (f"RLlib's SingleAgentEnvRunner sampling alone ({n} robots, 1 thread)", stock_1),
        (f"RLlib PPO on an instant env (0 env runners, {n} robots)", learner),
    ]
    print(
        f"\nrsl_rl PPO on Rh1Walk-v1 ({n} robots, one process), each round: "
        + ", ".join(f"{r:,.0f}" for r in rsl_rates)
        + " env steps/s"
    )
    print(
        "\n| what | env steps/s (median over rounds) | / rsl_rl PPO (median of the rounds' ratios) | rounds' ratios |"
    )
    print("|---|---|---|---|")
    print(f"| rsl_rl PPO on Rh1Walk-v1 ({n} robots, one process) | {med:,.0f} | 1.00 | |")
    for name, *_ in runs:
        rr = [rate / rsl for rate, rsl in zip(rates[name], rsl_rates, strict=True)]  # each to its round's
        print(f"| {name} | {np.median(rates[name]):,.0f} | {np.median(rr):.2f} | {' '.join(f'{x:.2f}' for x in rr)} |")
    print(
        "\nwhere an RLlib PPO iteration's time goes, per env step (µs, medians over rounds; "
        "rllib_rate's doc):\n| what | " + " | ".join(SPLIT) + " | all |\n|---|" + "---|" * (len(SPLIT) + 1)
    )
    for name, *_ in runs:
        med_split = {k: float(np.median([sp[k] for sp in splits[name]])) for k in SPLIT}
        print(f"| {name} | " + " | ".join(f"{med_split[k]:.1f}" for k in SPLIT) + f" | {sum(med_split.values()):.1f} |")
    print("\nmeasured once (ratios to the median rsl_rl rate):\n| what | env steps/s | / rsl_rl PPO |\n|---|---|---|")
    for name, rate in once:
        print(f"| {name} | {rate:,.0f} | {rate / med:.2f} |")
    rate0 = float(np.median(rates[runs[0][0]]))
    learn = 1e6 / rate0 - 1e6 / sampler
    print(
        f"\nper env step (µs): on one core, physics and reference {1e6 / env_1:.1f}, with NativeEnvRunner's "
        f"sampling {1e6 / sampler_1:.1f} (its overhead {1e6 / sampler_1 - 1e6 / env_1:.1f}), with RLlib's "
        f"SingleAgentEnvRunner {1e6 / stock_1:.1f} (its overhead {1e6 / stock_1 - 1e6 / env_1:.1f}); RLlib's PPO "
        f"update and bookkeeping on the learner ({args.threads} threads) {learn:.1f} (= 1/PPO with 0 env runners − "
        f"1/sampler alone); rsl_rl's whole step {1e6 / med:.1f}"
    )
    for title, p in (("NativeEnvRunner", parts), ("RLlib's SingleAgentEnvRunner", stock_parts)):
        print(f"\n{title} sampling on one core, {n} robots, by its own timers (µs per robot-step):")
        print("| part | µs |\n|---|---|")
        for k, v in p.items():
            print(f"| {k} | {v:.1f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
