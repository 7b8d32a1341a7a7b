"""Environment throughput: Rh1Walk-v0 beside Gymnasium's MuJoCo Humanoid-v5, in one run.

    python benchmarks/bench_env.py [--seconds 3]

Env steps per second and simulated seconds per wall second (steps/s × the env's dt: 0.02 s for
Rh1Walk-v0 at 50 Hz, 0.015 s for Humanoid-v5), for a single env, a ``SyncVectorEnv`` of 8, and
(Rh1Walk only) the native batched vector env of 64 and 256 robots; random actions throughout
(episodes end and reset as they do), plus Rh1Walk's zero action (walking the reference); and
Rh1Walk-v1 (online references): a fresh single env walking its commands and the native × 256; and
Rh1Walk-v1 on the MuJoCo backend (``backend="mujoco"``, ``docs/sim2sim.md``): single and native × 64, zero
action, beside the same on our simulator (skipped, with a line saying so, where mujoco is not installed).
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

import gymnasium as gym
import numpy as np

import rh1_env  # noqa: F401  (registers Rh1Walk-v0)


def run_single(env: gym.Env, seconds: float, zero: bool = False) -> float:
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    shape = env.action_space.shape
    n = 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        a = np.zeros(shape) if zero else rng.uniform(-1.0, 1.0, shape)
        _, _, term, trunc, _ = env.step(a)
        n += 1
        if term or trunc:
            env.reset()
    return n / (time.perf_counter() - t0)


def run_vector(env, seconds: float, zero: bool = False) -> float:
    """Vector env steps per second, random actions (or the zero action: walking the references)."""
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    shape = env.action_space.shape
    n = 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        env.step(np.zeros(shape) if zero else rng.uniform(-1.0, 1.0, shape))  # vector envs reset themselves
        n += 1
    return n * env.num_envs / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3.0, help="wall time per measurement")
    args = ap.parse_args()
    T = args.seconds
    warnings.filterwarnings("ignore")
    rows = []
    rh1_dt, hum_dt = 0.02, 0.015

    hum = run_single(gym.make("Humanoid-v5"), T)
    rows.append(("Humanoid-v5, single", hum, hum * hum_dt))
    hum8 = run_vector(gym.make_vec("Humanoid-v5", num_envs=8, vectorization_mode="sync"), T)
    rows.append(("Humanoid-v5, SyncVectorEnv × 8", hum8, hum8 * hum_dt))

    env = gym.make("Rh1Walk-v0")
    t0 = time.perf_counter()
    n_gaits = env.unwrapped.core.sampler.prefill()  # every gait of the grid: steady state, as in training
    print(f"prepared {n_gaits} reference gaits in {time.perf_counter() - t0:.1f} s (disk-cached after the first run)")
    run_single(env, 0.5)  # warm the compiled kernels
    ours = run_single(env, T)
    rows.append(("Rh1Walk-v0, single", ours, ours * rh1_dt))
    ours_zero = run_single(env, T, zero=True)
    rows.append(("Rh1Walk-v0, single, zero action (walking)", ours_zero, ours_zero * rh1_dt))
    sync8 = gym.make_vec("Rh1Walk-v0", num_envs=8, vectorization_mode="sync")
    run_vector(sync8, 0.5)
    ours8 = run_vector(sync8, T)
    rows.append(("Rh1Walk-v0, SyncVectorEnv × 8", ours8, ours8 * rh1_dt))
    native = {}
    for n in (64, 256):
        venv = gym.make_vec("Rh1Walk-v0", num_envs=n, vectorization_mode="vector_entry_point")
        run_vector(venv, 1.0)
        native[n] = run_vector(venv, T)
        rows.append((f"Rh1Walk-v0, native batched × {n}", native[n], native[n] * rh1_dt))

    # Rh1Walk-v1: references made online, nothing prepared: the single env from its first episode on
    v1 = gym.make("Rh1Walk-v1")
    run_single(v1, 0.5)  # compiled kernels warm (their numba cache is on disk after the first run)
    v1_single = run_single(gym.make("Rh1Walk-v1"), T, zero=True)
    rows.append(("Rh1Walk-v1, single, zero action, fresh env", v1_single, v1_single * rh1_dt))
    v1n = gym.make_vec("Rh1Walk-v1", num_envs=256, vectorization_mode="vector_entry_point")
    run_vector(v1n, 1.0)
    v1_256 = run_vector(v1n, T)
    rows.append(("Rh1Walk-v1, native batched × 256", v1_256, v1_256 * rh1_dt))

    # Rh1Walk-v1 on MuJoCo: the same env, references and rewards, MuJoCo's physics (one MjData per robot)
    mj = None
    try:
        import mujoco  # noqa: F401
    except ImportError:
        print("mujoco not installed: the MuJoCo backend rows are skipped (pip install .[mujoco])")
    else:
        mj1 = gym.make("Rh1Walk-v1", backend="mujoco")
        run_single(mj1, 0.5)
        mj_single = run_single(mj1, T, zero=True)
        rows.append(("Rh1Walk-v1 on MuJoCo, single, zero action", mj_single, mj_single * rh1_dt))
        x64 = {}
        for backend, name in (("ours", "Rh1Walk-v1 (ours)"), ("mujoco", "Rh1Walk-v1 on MuJoCo")):
            venv = gym.make_vec("Rh1Walk-v1", num_envs=64, vectorization_mode="vector_entry_point", backend=backend)
            run_vector(venv, 0.5, zero=True)
            x64[backend] = run_vector(venv, T, zero=True)
            rows.append((f"{name}, native × 64, zero action", x64[backend], x64[backend] * rh1_dt))
        mj = (mj_single, x64["mujoco"], x64["ours"])

    print(f"{os.cpu_count()} cores; {T:g} s per measurement; random actions unless stated")
    print(f"{'environment':<44}{'steps/s':>12}{'sim s / wall s':>16}")
    for name, sps, rt in rows:
        print(f"{name:<44}{sps:>12.0f}{rt:>16.1f}")
    print("\nratios (simulated seconds per wall second):")
    print(f"  single Rh1Walk / single Humanoid-v5           {ours * rh1_dt / (hum * hum_dt):6.2f}×  (goal ≥ 1)")
    for n, sps in native.items():
        label = f"native batched × {n} Rh1Walk / Humanoid-v5 sync × 8"
        print(f"  {label:<46}{sps * rh1_dt / (hum8 * hum_dt):6.2f}×  (goal ≥ 10)")
    print(f"  {'v1 native × 256 / v0 native × 256':<46}{v1_256 / native[256]:6.2f}×  (goal ≥ 0.7)")
    print(f"  {'v1 single (fresh) / single Humanoid-v5':<46}{v1_single * rh1_dt / (hum * hum_dt):6.2f}×  (goal ≥ 1.5)")
    if mj is not None:
        mj_single, m64, o64 = mj
        print(f"  {'v1 single, ours / MuJoCo backend':<46}{v1_single / mj_single:6.2f}×")
        print(f"  {'v1 native × 64, ours / MuJoCo backend':<46}{o64 / m64:6.2f}×")


if __name__ == "__main__":
    main()
