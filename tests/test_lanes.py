"""The generated SIMD substep kernels (dynamics.lanes) against independent references.

The oracles: the C library's sin and cos for the polynomial kernels, and the scalar
substep kernels of dynamics.simulator (the ones checked against Pinocchio, conservation
laws and closed forms in test_simulator) for the whole pipeline.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import dynamics as dyn
from dynamics import lanes


def _eval_sincos(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Run the generated sin/cos code as plain Python (same IEEE operations, no FMA) over x."""
    f = lanes._Fn("k", "sin, cos")
    lanes._F = f
    s, c = lanes._sincos(f.load(0))
    f.store(1, s)
    f.store(2, c)
    src = "\n".join(line for line in f.source().splitlines() if not line.startswith("@njit"))
    ns = {"np": np, "math": math, "sel": lambda c, a, b: a if c else b}  # the generated module's sel
    exec(src, ns)  # our own generated source
    n = x.size
    out_s, out_c = np.empty(n), np.empty(n)
    for k0 in range(0, n, lanes.LC):
        nl = min(lanes.LC, n - k0)
        W = np.zeros(3 * lanes.LC)
        W[:nl] = x[k0 : k0 + nl]
        ns["k"](W, None, nl)
        out_s[k0 : k0 + nl] = W[lanes.LC : lanes.LC + nl]
        out_c[k0 : k0 + nl] = W[2 * lanes.LC : 2 * lanes.LC + nl]
    return out_s, out_c


def test_polynomial_sin_cos_match_libm() -> None:
    rng = np.random.default_rng(5)
    x = np.concatenate([
        np.linspace(-40.0, 40.0, 4001),
        rng.uniform(-4.0, 4.0, 2000),
        np.arange(-16, 17) * (math.pi / 4),
        [0.0, -0.0, 1e-300, 1e-12, -1e-8, 0.5e-2, math.pi, -math.pi / 2],
    ])
    s, c = _eval_sincos(x)
    ref_s = np.array([math.sin(t) for t in x])
    ref_c = np.array([math.cos(t) for t in x])
    # within about 1 ulp of 1 everywhere, and relatively accurate near zero
    assert np.max(np.abs(s - ref_s)) <= 4.5e-16
    assert np.max(np.abs(c - ref_c)) <= 4.5e-16
    small = np.abs(x) < 1e-2
    assert np.all(np.abs(s[small] - ref_s[small]) <= 2.3e-16 * np.abs(ref_s[small]))


def _scenario(simd: bool, order: np.ndarray | None = None, floor_model: str = "coulomb"):
    """11 robots (a full lane block and a partial one): standing, kicked, at their joint stops,
    saturating their motors, pushed, and two lying on the floor (spheres all over the body)."""
    N = 11
    rng = np.random.default_rng(41)
    sim = dyn.BatchSimulator(N, config={"floor": {"model": floor_model}}, simd=simd)
    sim.set_pd_gains(400.0, 20.0)
    m = sim.model
    q0 = sim.standing_configuration()
    qs, vs = [], []
    for k in range(N):
        q = q0.copy()
        q[7:] += rng.normal(scale=0.05, size=m.njoints)
        v = rng.normal(scale=0.2, size=m.nv)
        if k >= 9:  # lying on its back
            q[3:7] = [math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4)]
            q[2] = 0.12
        qs.append(q)
        vs.append(v)
    taus = rng.normal(scale=4.0, size=(6, 4, N, m.njoints))
    targets = np.broadcast_to(q0[7:], (6, 4, N, m.njoints)) + rng.normal(scale=0.1, size=(6, 4, N, m.njoints))
    targets[:, :, 3] += 3.0  # far beyond the joint stops: effort clamp and stop springs
    order = np.arange(N) if order is None else order
    for k in range(N):
        q = qs[order[k]].copy()
        sim.reset_robot(k, q, vs[order[k]])
        if order[k] >= 9:  # lowest sphere 5 mm into the floor
            q[2] -= sim.contact_positions()[k, :, 2].min() + 0.005
            sim.reset_robot(k, q, vs[order[k]])
    for t in range(6):
        if t == 1:
            for k in range(N):
                if order[k] in (2, 7):
                    sim.push(0, [80.0, -30.0, 0.0], [0.0, 0.0, 5.0], duration=0.03, robots=[k])
        sim.step(taus[t][:, order], n_substeps=20, q_target=np.ascontiguousarray(targets[t][:, order]))
    return sim


@pytest.mark.parametrize("floor_model", ["coulomb", "paper"])
def test_lanes_agree_with_the_scalar_kernels(floor_model: str) -> None:
    a = _scenario(True, floor_model=floor_model)
    b = _scenario(False, floor_model=floor_model)
    assert np.all(a.status == 0) and np.all(b.status == 0)
    assert np.any(a.contact_force[9:, :, 2] > 0.0)  # the lying robots touch with non-foot spheres
    nq = a.model.nq
    np.testing.assert_allclose(a.states[:, :nq], b.states[:, :nq], rtol=0, atol=1e-10)
    np.testing.assert_allclose(a.states[:, nq:], b.states[:, nq:], rtol=0, atol=1e-8)
    np.testing.assert_allclose(a.contact_force, b.contact_force, rtol=0, atol=1e-6)
    np.testing.assert_allclose(a.applied_torque, b.applied_torque, rtol=0, atol=1e-7)
    np.testing.assert_allclose(a.measurements, b.measurements, rtol=0, atol=1e-8)
    np.testing.assert_array_equal(a.time, b.time)
    np.testing.assert_allclose(a.push_time, b.push_time, rtol=0, atol=1e-15)


def test_lane_numbers_do_not_depend_on_the_lane() -> None:
    a = _scenario(True)
    perm = np.array([10, 4, 0, 8, 1, 9, 3, 6, 2, 7, 5])
    b = _scenario(True, order=perm)
    for k in range(11):
        np.testing.assert_array_equal(b.states[k], a.states[perm[k]])
        np.testing.assert_array_equal(b.contact_force[k], a.contact_force[perm[k]])


def test_generated_source_is_cached_by_hash() -> None:
    sim = dyn.BatchSimulator(2)
    sim.step(None, 1)
    mod = sim._lane_kernels()
    path = mod.__file__
    assert str(lanes.kernel_dir()) in path and "do not edit" in open(path).read()
    assert sim._lane_kernels() is mod
