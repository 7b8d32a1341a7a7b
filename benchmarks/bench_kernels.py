"""µs per call of our RNEA and CRBA beside Pinocchio's, on the same URDF, in one run.

    python benchmarks/bench_kernels.py [--calls 20000] [--repeat 7]

Two figures for ours: called from Python (what a user's script pays: argument
checks, numba dispatch, the kernel) and inside a compiled loop (the kernel alone,
what the simulator pays). Pinocchio is called from Python (its only entry here),
so the fair ratio is Python-to-Python; the compiled figure shows the headroom.
Timings are the best of --repeat runs of --calls calls over a fixed set of
random states.
"""

from __future__ import annotations

import argparse
import platform
import time
import timeit

import numpy as np
import pinocchio as pin
from numba import njit

import dynamics as dyn
from dynamics.crba import crba_kernel
from dynamics.model import RH1_URDF
from dynamics.rnea import rnea_kernel


@njit(cache=True)
def _rnea_loop(n, topology, body_kin, gravity, Q, V, A, work, tau):
    for k in range(n):
        j = k % Q.shape[0]
        rnea_kernel(topology, body_kin, gravity, Q[j], V[j], A[j], work, tau)


@njit(cache=True)
def _crba_loop(n, topology, body_kin, Q, work, composite, fbuf, M):
    for k in range(n):
        crba_kernel(topology, body_kin, Q[k % Q.shape[0]], work, composite, fbuf, M)


def best_us(fn, calls: int, repeat: int) -> float:
    return min(timeit.repeat(fn, number=1, repeat=repeat)) / calls * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    n, rep = args.calls, args.repeat

    model = dyn.rh1_model()
    data = model.create_data()
    pmodel = pin.buildModelFromUrdf(str(RH1_URDF), pin.JointModelFreeFlyer())
    pdata = pmodel.createData()
    rng = np.random.default_rng(0)
    S = 64
    Q = np.array([dyn.random_configuration(model, rng) for _ in range(S)])
    V = rng.normal(size=(S, model.nv))
    A = rng.normal(size=(S, model.nv))
    # Pinocchio's own states (its joint order differs; timing does not depend on it).
    Qp = np.array([pin.randomConfiguration(pmodel, -np.ones(pmodel.nq), np.ones(pmodel.nq)) for _ in range(S)])
    Vp, Ap = V.copy(), A.copy()

    # Warm up every path (compilation, caches).
    _rnea_loop(10, model.topology, model.body_kin, model.gravity, Q, V, A, data.body_work, data.tau)
    _crba_loop(10, model.topology, model.body_kin, Q, data.body_work, data.composite, data.fbuf, data.M)
    dyn.rnea(model, data, Q[0], V[0], A[0])
    dyn.crba(model, data, Q[0])

    def ours_rnea():
        for k in range(n):
            j = k % S
            dyn.rnea(model, data, Q[j], V[j], A[j])

    def pin_rnea():
        for k in range(n):
            j = k % S
            pin.rnea(pmodel, pdata, Qp[j], Vp[j], Ap[j])

    def ours_crba():
        for k in range(n):
            dyn.crba(model, data, Q[k % S])

    def pin_crba():
        for k in range(n):
            pin.crba(pmodel, pdata, Qp[k % S])

    def loop_rnea():
        _rnea_loop(n, model.topology, model.body_kin, model.gravity, Q, V, A, data.body_work, data.tau)

    def loop_crba():
        _crba_loop(n, model.topology, model.body_kin, Q, data.body_work, data.composite, data.fbuf, data.M)

    # Interleave ours and Pinocchio's so that machine noise hits both alike.
    res = {}
    for name, fn in (
        ("pin_rnea", pin_rnea),
        ("ours_rnea", ours_rnea),
        ("loop_rnea", loop_rnea),
        ("pin_crba", pin_crba),
        ("ours_crba", ours_crba),
        ("loop_crba", loop_crba),
    ):
        res[name] = best_us(fn, n, rep)

    print(
        f"Rh-1: nq={model.nq} nv={model.nv} bodies={model.nbodies}; pinocchio {pin.__version__}; "
        f"{platform.processor() or platform.machine()}; {n} calls × best of {rep}"
    )
    print(f"{'kernel':<8}{'pinocchio (py)':>16}{'ours (py)':>12}{'ratio':>8}{'ours (compiled loop)':>23}{'ratio':>8}")
    for k in ("rnea", "crba"):
        p, o, c = res[f"pin_{k}"], res[f"ours_{k}"], res[f"loop_{k}"]
        print(f"{k:<8}{p:>13.2f} µs{o:>9.2f} µs{o / p:>7.2f}×{c:>20.2f} µs{c / p:>7.2f}×")
    print("ratio = ours / Pinocchio (goal ≤ 1.5×); timestamp", time.strftime("%Y-%m-%d %H:%M:%S"))


if __name__ == "__main__":
    main()
