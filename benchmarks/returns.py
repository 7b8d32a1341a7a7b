"""Episode returns on Rh1Walk-v0 over seeded episodes: zero action, the scripted policy, random actions.

    python benchmarks/returns.py [--episodes 10]

Every controller sees the same reference gaits (seeds 0 … n−1). Prints mean ± standard deviation
of the return, the episode length and the number of falls.
"""

from __future__ import annotations

import argparse
import warnings

import gymnasium as gym
import numpy as np

import rh1_env  # noqa: F401  (registers Rh1Walk-v0)
from agents.scripted import ScriptedPolicy


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=10)
    args = ap.parse_args()
    warnings.filterwarnings("ignore")
    env = gym.make("Rh1Walk-v0")
    scripted = ScriptedPolicy(env)
    rng = np.random.default_rng(0)
    policies = {
        "zero action (reference + PD + feed-forward)": lambda obs: np.zeros(env.action_space.shape),
        "scripted policy (ZMP stabiliser)": scripted,
        "random actions": lambda obs: rng.uniform(-1.0, 1.0, env.action_space.shape),
    }
    print(f"{'controller':<46}{'return':>18}{'steps':>10}{'falls':>7}")
    for name, pi in policies.items():
        rets, lens, falls = [], [], 0
        for seed in range(args.episodes):
            obs, _ = env.reset(seed=seed)
            scripted.reset()
            ret, n = 0.0, 0
            while True:
                obs, r, term, trunc, _ = env.step(pi(obs))
                ret += r
                n += 1
                if term or trunc:
                    falls += int(term)
                    break
            rets.append(ret)
            lens.append(n)
        print(f"{name:<46}{np.mean(rets):>10.0f} ± {np.std(rets):<5.0f}{np.mean(lens):>10.0f}{falls:>7d}")


if __name__ == "__main__":
    main()
