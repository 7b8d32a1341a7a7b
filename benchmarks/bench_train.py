"""Where PPO's wall-clock time goes on this machine: the env alone, the learner alone, and both, for each
trainer we ship (rsl_rl and stable-baselines3), on the same update settings, in one run.

    python benchmarks/bench_train.py [--envs 64] [--rollout 32] [--epochs 5] [--minibatches 4] [--iters 20]

Settings (defaults = ``configs/rsl_rl/scratch.yaml``): ``--envs`` robots, ``--rollout`` steps per robot
per update (samples per update = envs × rollout), ``--epochs`` passes over them in ``--minibatches``
minibatches, an MLP of ``--hidden`` units (actor and critic each), CPU torch with ``--threads``
threads. Rows, in env steps per second:

- *env alone*: the native batched Rh1Walk-v1 (``Rh1WalkV1VectorEnv``) with random actions;
- *learner alone*: each trainer's PPO on an instant env (constant observations, no physics) of the same
  shapes: collection is then only the policy's forward passes, the update is the same;
- *with learning*: each trainer's PPO on Rh1Walk-v1 (rsl_rl through ``RslRlVecEnv``, SB3 through
  ``SB3VecEnv``), iterations after the first (warm-up).

The last column divides by the env alone: the share of the env's speed left once it learns.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import time

import numpy as np
import torch

ENV = {"action_mode": "pose", "feedforward": False, "residual_scale": 0.5}  # configs/rsl_rl/scratch.yaml's


def env_alone(n: int, steps: int) -> float:
    from rh1_env.command_env import Rh1WalkV1VectorEnv

    env = Rh1WalkV1VectorEnv(n, max_episode_steps=1000, **ENV)
    env.core.footsteps_in_info = False
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    a = rng.uniform(-0.3, 0.3, (steps + 20, n, 21))
    for t in range(20):
        env.step(a[t])
    t0 = time.perf_counter()
    for t in range(steps):
        env.step(a[20 + t])
    return n * steps / (time.perf_counter() - t0)


def rsl_cfg(args) -> dict:
    return {
        "num_steps_per_env": args.rollout,
        "save_interval": 10**9,
        "obs_groups": {"actor": ["policy"], "critic": ["critic"]},
        "algorithm": {
            "class_name": "PPO",
            "num_learning_epochs": args.epochs,
            "num_mini_batches": args.minibatches,
            "learning_rate": 1e-3,
            "schedule": "fixed",
        },
        "actor": {
            "class_name": "MLPModel",
            "hidden_dims": args.hidden,
            "activation": "elu",
            "obs_normalization": True,
            "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": 0.3},
        },
        "critic": {
            "class_name": "MLPModel",
            "hidden_dims": args.hidden,
            "activation": "elu",
            "obs_normalization": True,
        },
        "logger": "tensorboard",
        "check_for_nan": True,
    }


class InstantRsl:
    """An rsl_rl VecEnv of Rh1Walk-v1's shapes that costs nothing: constant observations and rewards."""

    def __init__(self, n: int) -> None:
        from tensordict import TensorDict

        from rh1_env.rsl_rl_env import PRIVILEGED_SIZE

        self.num_envs, self.num_actions, self.max_episode_length, self.device, self.cfg = n, 21, 1000, "cpu", {}
        self.episode_length_buf = torch.zeros(n, dtype=torch.long)
        self.obs = TensorDict(
            {"policy": torch.zeros(n, 105), "critic": torch.zeros(n, 105 + PRIVILEGED_SIZE)}, batch_size=[n]
        )
        self.rew, self.done = torch.ones(n), torch.zeros(n, dtype=torch.bool)
        self.extras = {"time_outs": self.done}

    def get_observations(self):
        return self.obs

    def step(self, actions):
        return self.obs, self.rew, self.done, self.extras


def rsl_rate(env, args, iters: int) -> float:
    from rsl_rl.runners import OnPolicyRunner

    with contextlib.redirect_stdout(io.StringIO()):
        runner = OnPolicyRunner(env, rsl_cfg(args), log_dir=None, device="cpu")
        runner.learn(1)  # warm-up
        t0 = time.perf_counter()
        runner.learn(iters)
    return env.num_envs * args.rollout * iters / (time.perf_counter() - t0)


def sb3_model(venv, args):
    from stable_baselines3 import PPO

    n = venv.num_envs
    return PPO(
        "MlpPolicy",
        venv,
        n_steps=args.rollout,
        batch_size=n * args.rollout // args.minibatches,
        n_epochs=args.epochs,
        learning_rate=1e-3,
        policy_kwargs={"net_arch": list(args.hidden), "activation_fn": torch.nn.ELU},
        device="cpu",
        seed=0,
    )


def sb3_rate(venv, args, iters: int) -> float:
    model = sb3_model(venv, args)
    per = venv.num_envs * args.rollout
    model.learn(per)  # warm-up
    t0 = time.perf_counter()
    model.learn(per * iters, reset_num_timesteps=False)
    return per * iters / (time.perf_counter() - t0)


def instant_sb3(n: int):
    from gymnasium import spaces
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv

    class Instant(VecEnv):
        def __init__(self) -> None:
            super().__init__(n, spaces.Box(-np.inf, np.inf, (105,), np.float32), spaces.Box(-1, 1, (21,), np.float32))
            self.obs = np.zeros((n, 105), np.float32)
            self.rew = np.ones(n, np.float32)
            self.done = np.zeros(n, bool)
            self.infos = [{} for _ in range(n)]

        def reset(self):
            return self.obs

        def step_async(self, actions) -> None:
            pass

        def step_wait(self):
            return self.obs, self.rew, self.done, self.infos

        def close(self) -> None:
            pass

        def get_attr(self, attr_name, indices=None):
            return [None] * n

        def set_attr(self, attr_name, value, indices=None) -> None:
            pass

        def env_method(self, method_name, *a, indices=None, **k):
            return [None] * n

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * n

    return Instant()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("--envs", type=int, default=64)
    ap.add_argument("--rollout", type=int, default=32)
    ap.add_argument("--epochs", type=int, default=5)
    ap.add_argument("--minibatches", type=int, default=4)
    ap.add_argument("--hidden", type=int, nargs="+", default=[256, 128])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--iters", type=int, default=20, help="PPO updates timed per row")
    args = ap.parse_args(argv)
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    from rh1_env.rsl_rl_env import RslRlVecEnv
    from rh1_env.vector_env import SB3VecEnv

    n = args.envs
    print(
        f"{n} robots × {args.rollout} steps = {n * args.rollout} samples per update, {args.epochs} epochs × "
        f"{args.minibatches} minibatches, MLP {args.hidden}, torch {torch.__version__} with {args.threads} threads"
    )
    env_rate = env_alone(n, 300)
    rows = [("env alone (native Rh1Walk-v1)", env_rate)]
    rows.append(("rsl_rl learner alone (instant env)", rsl_rate(InstantRsl(n), args, args.iters)))
    rows.append(("SB3 learner alone (instant env)", sb3_rate(instant_sb3(n), args, args.iters)))
    env = RslRlVecEnv(n, seed=0, **ENV)
    rows.append(("rsl_rl PPO on Rh1Walk-v1", rsl_rate(env, args, args.iters)))
    venv = SB3VecEnv(n, version="v1", **ENV)
    venv.seed(0)
    venv.venv.core.footsteps_in_info = False
    rows.append(("SB3 PPO on Rh1Walk-v1", sb3_rate(venv, args, args.iters)))
    print("| what | env steps/s | / env alone |\n|---|---|---|")
    for name, r in rows:
        print(f"| {name} | {r:,.0f} | {r / env_rate:.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
