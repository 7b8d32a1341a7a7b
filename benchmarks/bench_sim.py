"""Simulator speed, in one run: ABA beside Pinocchio, real-time factors, batched throughput,
and a 10 s simulation beside the seed paper's Table II.

    python benchmarks/bench_sim.py [--quick]

Real-time factor = simulated seconds per wall-clock second. Standing: joint PD at the home
posture on the default floor; falling: no torques (paper Fig. 6). Batched: N robots standing,
one compiled call per step: the SIMD lane kernels of ``dynamics.lanes`` (blocks of 8 robots,
``prange`` over blocks on this machine's cores) beside the scalar kernels (``simd=False``).
"""

from __future__ import annotations

import argparse
import os
import time
import timeit

import numba
import numpy as np
import pinocchio as pin
from numba import njit

import dynamics as dyn
from dynamics.aba import aba_kernel
from dynamics.model import RH1_URDF

PAPER_TABLE_II = {"euler": 16.0, "rk4": 40.0}  # s, Matlab, AMD Athlon 64 3200+, 21-DOF Rh-1


@njit(cache=True)
def _aba_loop(n, topology, body_kin, gravity, Q, V, T, fext, arm, work, ab, scratch, qdd):
    for k in range(n):
        j = k % Q.shape[0]
        aba_kernel(topology, body_kin, gravity, Q[j], V[j], T[j], fext, arm, work, ab, scratch, qdd)


def bench_aba(calls: int) -> dict:
    model = dyn.rh1_model()
    data = model.create_data()
    pmodel = pin.buildModelFromUrdf(str(RH1_URDF), pin.JointModelFreeFlyer())
    pdata = pmodel.createData()
    rng = np.random.default_rng(0)
    S = 64
    Q = np.array([dyn.random_configuration(model, rng) for _ in range(S)])
    V = rng.normal(size=(S, model.nv))
    T = rng.normal(scale=10.0, size=(S, model.nv))
    Qp = np.array([pin.randomConfiguration(pmodel, -np.ones(pmodel.nq), np.ones(pmodel.nq)) for _ in range(S)])
    args = (
        model.topology,
        model.body_kin,
        model.gravity,
        Q,
        V,
        T,
        data.fext_zero,
        data.zero_nb,
        data.body_work,
        data.aba_work,
        data.aba_scratch,
        data.ddq,
    )
    _aba_loop(10, *args)
    dyn.aba(model, data, Q[0], V[0], T[0])

    def ours():
        for k in range(calls):
            j = k % S
            dyn.aba(model, data, Q[j], V[j], T[j])

    def theirs():
        for k in range(calls):
            j = k % S
            pin.aba(pmodel, pdata, Qp[j], V[j], T[j])

    def loop():
        _aba_loop(calls, *args)

    best = {
        name: min(timeit.repeat(fn, number=1, repeat=7)) / calls * 1e6
        for name, fn in (("pin", theirs), ("ours", ours), ("loop", loop))
    }
    return best


def realtime_factor(sim: dyn.Simulator, seconds: float, chunk: int = 1000) -> float:
    n = round(seconds / sim.dt)
    sim.step(None, n_substeps=10)  # warm up
    t0 = time.perf_counter()
    done = 0
    while done < n:
        k = min(chunk, n - done)
        sim.step(None, n_substeps=k)
        done += k
    return n * sim.dt / (time.perf_counter() - t0)


def standing_sim(integrator: str) -> dyn.Simulator:
    sim = dyn.Simulator(integrator=integrator)
    sim.set_pd_gains(300.0, 15.0)
    return sim


def batch_throughput(n: int, seconds: float, simd: bool = True) -> float:
    batch = dyn.BatchSimulator(n, simd=simd)
    batch.set_pd_gains(300.0, 15.0)
    batch.step(None, 20)  # warm up the thread pool
    batch.step(None, 20)
    steps = max(5, round(seconds / (batch.dt * 20)))  # seconds simulated per robot
    t0 = time.perf_counter()
    for _ in range(steps):
        batch.step(None, 20)  # 50 Hz control, 20 substeps per call
    return n * steps * 20 * batch.dt / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="shorter runs (noisier)")
    args = ap.parse_args()
    secs = 1.0 if args.quick else 3.0
    print(
        f"numba {numba.__version__} threads={numba.get_num_threads()} cores={os.cpu_count()}; "
        f"pinocchio {pin.__version__}"
    )

    aba = bench_aba(5000 if args.quick else 20000)
    print("\nABA (Rh-1, nv = 27), µs per call")
    print(f"  pinocchio.aba (Python)      {aba['pin']:7.2f}")
    print(f"  dynamics.aba  (Python)      {aba['ours']:7.2f}   ratio {aba['ours'] / aba['pin']:.2f}× (goal ≤ 1.5×)")
    print(f"  aba_kernel (compiled loop)  {aba['loop']:7.2f}   ratio {aba['loop'] / aba['pin']:.2f}×")

    print(f"\nOne robot, default floor, dt = {dyn.SimConfig.load().dt * 1e3:g} ms: simulated s per wall s")
    for integ in ("euler", "rk4"):
        stand = realtime_factor(standing_sim(integ), secs)
        fall = realtime_factor(dyn.Simulator(integrator=integ), secs)
        goal = "   (goal ≥ 200× with Euler)" if integ == "euler" else ""
        print(f"  {integ:<5}  standing {stand:8.1f}×   falling {fall:8.1f}×{goal}")

    print("\nBatched, standing, Euler, 20 substeps per call: aggregate simulated s per wall s")
    print("  (lane kernels: dynamics.lanes, 8 robots per SIMD block; scalar: simd=False, one robot per iteration)")
    for n in (1, 64, 256):
        t = secs if n == 1 else secs / 8
        rt = batch_throughput(n, t)
        rs = batch_throughput(n, t, simd=False)
        goal = "   (goal ≥ 2000×)" if n > 1 else ""
        print(f"  N = {n:<4} lanes {rt:8.1f}×   scalar {rs:8.1f}×   ratio {rt / rs:4.1f}×{goal}")

    print("\nA 10 s simulation (standing, one robot) beside the paper's Table II (Matlab, 21 DOF)")
    for integ in ("euler", "rk4"):
        sim = standing_sim(integ)
        sim.step(None, 10)
        t0 = time.perf_counter()
        sim.step(None, n_substeps=round(10.0 / sim.dt))
        wall = time.perf_counter() - t0
        print(
            f"  {integ:<5}  ours {wall:7.3f} s   paper {PAPER_TABLE_II[integ]:5.1f} s   "
            f"{PAPER_TABLE_II[integ] / wall:7.0f}× faster (different machines and years: indicative)"
        )


if __name__ == "__main__":
    main()
