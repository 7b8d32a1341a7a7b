"""Learning is seen: each shipped trainer (rsl_rl, stable-baselines3 PPO, RLlib PPO), driven through its own
``train`` entry point, makes a policy that does measurably better than the same network before training, on a
small task whose answer is known; the same training on the sign-flipped reward does not.

The task (:data:`STAND`): Rh1Walk-v1 (the SB3 trainer, which trains v0 only, on Rh1Walk-v0), every command zero,
episodes starting from the standing reference, ``action_mode: pose`` with ``residual_scale: 1.0`` rad and no
feed-forward: the joint targets are the standing pose + 1 rad · a. Its answer is known: a = 0 (the PD holding the
standing pose) stands for the whole episode (:data:`T` steps, 2 s), about 4 reward per step. A randomly initialised
network's feedback on the 105 observations (joint velocities of a few rad/s among them) pushes the joints about and
the robot falls within a second. The reward is the env's default one, dominated by alive + tracking of the standing
reference, so surviving and holding still is what it asks.

The oracle: every policy is played deterministically (its Gaussian's mean, through the trainer's own loader:
``RslRlPolicy``, ``PPO.load(...).predict(deterministic=True)``, ``RllibPolicy``) on the same 64 robots, the same reset
seeds, on the ORIGINAL reward, until each one's first fall or :data:`T` steps; the score is the mean episode return.
The untrained policy is the trainer's own network at its initialisation (the same seed, a run of 0 iterations).
Criterion (:func:`learned`): trained − untrained ≥ :data:`MARGIN` return, and at least :data:`K_SE` standard errors
of the difference. The control: every reward weight negated (``reward_weights``) must fail that criterion.

No observation normaliser in the actor: a normaliser's statistics alone (fitted in the rollouts, no gradient step)
change what the untrained network outputs, and on this task did more than PPO (20 rsl_rl iterations, actor
normaliser on, init_std 0.3, adaptive lr 1e-3: the run with ``learning_rate: 0`` scored 193, the trained one 161,
the sign-flipped one 111, the untrained network 4.7): such a test passes the flipped control. The critics keep
theirs (they are not played).

Budgets (80 iterations of 32 robots × 32 steps for rsl_rl and RLlib, 65,536 steps for SB3, learning rate 3e-4 for
all three) were set on seeds 1–6: with 16 robots (and SB3 at 1e-3) rsl_rl and SB3 each missed the criterion at one or
two of them. Seen on this machine at the default seed 1 (bit for bit repeatable): gains rsl_rl +54.6 ± 2.4, SB3
+47.8 ± 4.0, RLlib +43.3 ± 1.8; flipped −45.6, −70.0, −69.4. The smallest over seeds 1–6: rsl_rl +28.5 ± 1.7, SB3
+22.5 ± 5.2, RLlib +37.1 ± 1.7. On seeds 7 and 8, used for nothing else, every case passes (smallest gain: RLlib
+24.6 ± 1.4). ``LEARN_SEED=N`` runs another seed.

CPU cost: one numba and one torch thread (parallel kernels on two shared cores spin), 32 robots in training, 64 in
evaluation, short episodes.
"""

from __future__ import annotations

import copy
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

from agents.run_config import env_kwargs
from rh1_env.core import EnvConfig

T = 100  # steps per episode (2 s at 50 Hz), in training and evaluation
N_ENVS = 32  # robots in training
EVAL_ROBOTS = 64
EVAL_SEED = 1000  # evaluation robot i resets with EVAL_SEED + i
MARGIN = 10.0  # return: trained − untrained must be at least this
K_SE = 3.0  # and this many standard errors of the difference
SEED = int(__import__("os").environ.get("LEARN_SEED", "1"))  # network and robot seeds (others: by hand)

STAND = {
    "action_mode": "pose",
    "residual_scale": 1.0,
    "feedforward": False,
    "reference_init": [0.0, 0.0],
    "command_ranges": {"vx": [0.0, 0.0], "vy": [0.0, 0.0], "wz": [0.0, 0.0]},
    "command_zero_probability": 1.0,
}
STAND_V0 = {k: STAND[k] for k in ("action_mode", "residual_scale", "feedforward")}  # Rh1Walk-v0 (SB3)
FLIPPED = {k: -v for k, v in EnvConfig().reward_weights.items()}


def task_env(sign: str, version: str = "v1") -> dict:
    """The env keyword arguments of the task, with every reward weight negated for ``sign`` ``flipped``."""
    env = copy.deepcopy(STAND if version == "v1" else STAND_V0)
    if sign == "flipped":
        env["reward_weights"] = dict(FLIPPED)
    return env


def play(policy: Callable[[np.ndarray], np.ndarray], version: str = "v1") -> tuple[np.ndarray, np.ndarray]:
    """Per evaluation robot, the ORIGINAL-reward return and the length of its first episode (up to :data:`T`
    steps) under ``policy`` (batched, deterministic), on the task's env (Rh1Walk-``version``), robots reset with
    seeds EVAL_SEED + i."""
    from rh1_env.command_env import Rh1WalkV1VectorEnv
    from rh1_env.vector_env import Rh1WalkVectorEnv

    cls, kwargs = (Rh1WalkV1VectorEnv, STAND) if version == "v1" else (Rh1WalkVectorEnv, STAND_V0)
    env = cls(EVAL_ROBOTS, max_episode_steps=None, autoreset_mode="SameStep", parallel=False, **env_kwargs(kwargs))
    obs, _ = env.reset(seed=EVAL_SEED)
    ret, length = np.zeros(EVAL_ROBOTS), np.zeros(EVAL_ROBOTS)
    alive = np.ones(EVAL_ROBOTS, dtype=bool)
    for _ in range(T):
        obs, reward, terminated, _, _ = env.step(np.asarray(policy(obs), dtype=np.float64))
        ret += np.where(alive, reward, 0.0)
        length += alive
        alive &= ~terminated
        if not alive.any():
            break
    env.close()
    return ret, length


def learned(trained: np.ndarray, untrained: np.ndarray) -> tuple[bool, float, float]:
    """The criterion: (passes, mean return gain, its standard error) of per-robot returns, trained − untrained
    (paired: the same robots and reset seeds)."""
    d = trained - untrained
    gain, se = float(d.mean()), float(d.std(ddof=1) / np.sqrt(len(d)))
    return gain >= MARGIN and gain >= K_SE * se, gain, se


@pytest.fixture(scope="module", autouse=True)
def one_thread() -> Iterator[None]:
    """numba's parallel kernels and torch on one thread each (on two shared cores their spinning threads cost
    ten times the CPU); the numbers are the same for any thread count."""
    import numba
    import torch

    n, t = numba.get_num_threads(), torch.get_num_threads()
    numba.set_num_threads(1)
    torch.set_num_threads(1)
    yield
    numba.set_num_threads(n)
    torch.set_num_threads(t)


# -- the trainers, each through its train() ---------------------------------------------------------------------

RSL_ITERATIONS = 80


def rsl_config(sign: str) -> dict:
    """rsl_rl run config: 32 robots × 32 steps per iteration, MLP [64, 64], no actor observation normaliser."""
    return {
        "seed": SEED,
        "n_envs": N_ENVS,
        "max_iterations": RSL_ITERATIONS,
        "max_episode_length": T,
        "torch_threads": 1,
        "init_at_random_ep_len": False,
        "env": task_env(sign),
        "runner": {
            "num_steps_per_env": 32,
            "save_interval": 10_000,
            "obs_groups": {"actor": ["policy"], "critic": ["critic"]},
            "algorithm": {
                "class_name": "PPO",
                "num_learning_epochs": 5,
                "num_mini_batches": 4,
                "learning_rate": 3.0e-4,
                "schedule": "fixed",
                "entropy_coef": 0.0,
                "gamma": 0.98,
            },
            "actor": {
                "class_name": "MLPModel",
                "hidden_dims": [64, 64],
                "activation": "elu",
                "obs_normalization": False,
                "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": 0.1},
            },
            "critic": {
                "class_name": "MLPModel",
                "hidden_dims": [64, 64],
                "activation": "elu",
                "obs_normalization": True,
            },
        },
    }


def rsl_policy(sign: str, out: Path, iterations: int) -> Callable[[np.ndarray], np.ndarray]:
    from agents.train_rsl import RslRlPolicy, load_config, train

    cfg = rsl_config(sign)
    run = train(cfg, name=f"rsl_{sign}_{iterations}", out=out, iterations=iterations, progress=False)
    return RslRlPolicy(run / "final_model.pt", config=load_config(cfg))


SB3_STEPS = 65_536


def sb3_config(sign: str) -> dict:
    """SB3 run config: Rh1Walk-v0, 32 robots × 32 steps per update, MLP [64, 64] with PyTorch's
    default initialisation (SB3's orthogonal one scales the action layer by 0.01: its untrained mean is a ≈ 0,
    the task's answer), no observation normalisation (reward normalisation on)."""
    return {
        "seed": SEED,
        "total_timesteps": SB3_STEPS,
        "n_envs": N_ENVS,
        "env": task_env(sign, "v0"),
        "ppo": {
            "learning_rate": 3.0e-4,
            "n_steps": 32,
            "batch_size": 128,
            "n_epochs": 5,
            "gamma": 0.98,
            "policy_kwargs": {"net_arch": [64, 64], "ortho_init": False, "log_std_init": float(np.log(0.1))},
        },
        "vecnormalize": {"norm_obs": False, "norm_reward": True},
        "eval": {"freq": 10_000_000, "episodes": 1, "n_envs": 1},
        "checkpoint_freq": 10_000_000,
    }


def sb3_policy(sign: str, out: Path, steps: int) -> Callable[[np.ndarray], np.ndarray]:
    from stable_baselines3 import PPO

    from agents.train_ppo import train

    warnings.filterwarnings("ignore")
    run = train(sb3_config(sign), name=f"sb3_{sign}_{steps}", out=out, timesteps=steps, progress=False)
    model = PPO.load(run / "final_model.zip", device="cpu")
    return lambda obs: model.predict(obs, deterministic=True)[0]


RLLIB_ITERATIONS = 80


def rllib_config(sign: str) -> dict:
    """RLlib run config: the driver samples (no env runner actor), 32 robots × 32 steps per update, MLP [64, 64]."""
    return {
        "seed": SEED,
        "num_env_runners": 0,
        "envs_per_runner": N_ENVS,
        "rollout_fragment_length": 32,
        "max_iterations": RLLIB_ITERATIONS,
        "checkpoint_interval": 1000,
        "torch_threads": 1,
        "max_episode_length": T,
        "env": task_env(sign),
        "ppo": {"num_epochs": 5, "num_minibatches": 4, "lr": 3.0e-4, "gamma": 0.98, "entropy_coeff": 0.0},
        "model": {"fcnet_hiddens": [64, 64], "init_std": 0.1},
    }


def rllib_policy(sign: str, out: Path, iterations: int) -> Callable[[np.ndarray], np.ndarray]:
    from agents.train_rllib import RllibPolicy, init_ray, load_config, train

    init_ray(None, num_cpus=2)
    cfg = rllib_config(sign)
    run = train(cfg, name=f"rllib_{sign}_{iterations}", out=out, iterations=iterations, progress=False)
    return RllibPolicy(run / "checkpoint", config=load_config(cfg))


TRAINERS = {
    "rsl_rl": (rsl_policy, RSL_ITERATIONS, "v1"),
    "sb3": (sb3_policy, SB3_STEPS, "v0"),
    "rllib": (rllib_policy, RLLIB_ITERATIONS, "v1"),
}
_untrained: dict[str, np.ndarray] = {}


@pytest.fixture(scope="module")
def ray_down() -> Iterator[None]:
    """Ray, when an RLlib case started it, shut down after this module."""
    yield
    try:
        import ray
    except ImportError:
        return
    if ray.is_initialized():
        ray.shutdown()


@pytest.mark.parametrize("sign", ["original", "flipped"])
@pytest.mark.parametrize("trainer", list(TRAINERS))
def test_training_beats_the_untrained_policy_and_a_flipped_reward_does_not(
    trainer: str, sign: str, tmp_path_factory, ray_down
) -> None:
    """``trainer``'s own ``train`` on the standing task (module doc), with the task's reward (``original``) or every
    weight negated (``flipped``); played deterministically on the original reward, the trained policy's mean return
    beats the untrained network's (the same seed, 0 iterations) by MARGIN and K_SE standard errors (``original``),
    and does not (``flipped``: it is taught to fall, the oracle's criterion must fail)."""
    pytest.importorskip({"rsl_rl": "rsl_rl", "sb3": "stable_baselines3", "rllib": "ray.rllib"}[trainer])
    make, budget, version = TRAINERS[trainer]
    out = tmp_path_factory.mktemp(f"{trainer}_{sign}")
    if trainer not in _untrained:
        _untrained[trainer] = play(make("original", out, 0), version)[0]
    before = _untrained[trainer]
    after, length = play(make(sign, out, budget), version)
    ok, gain, se = learned(after, before)
    print(
        f"{trainer} {sign}: untrained {before.mean():.1f}, trained {after.mean():.1f} (mean length {length.mean():.1f}"
        f" of {T}), gain {gain:+.1f} ± {se:.1f}"
    )
    assert ok == (sign == "original"), (
        f"{trainer}, {sign} reward: return {before.mean():.1f} → {after.mean():.1f}, gain {gain:+.1f} ± {se:.1f} "
        f"(criterion: ≥ {MARGIN} and ≥ {K_SE} SE)"
    )
