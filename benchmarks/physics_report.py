"""The physics checks as numbers: errors against Pinocchio, conservation, the floor, convergence.

    python benchmarks/physics_report.py [--states 100]

The tests assert bounds on these quantities; this script prints the values themselves (for
closing notes, papers and regressions), each computed against an independent oracle.
"""

from __future__ import annotations

import argparse

import numpy as np
import pinocchio as pin

import dynamics as dyn
from dynamics.model import RH1_URDF

NO_FLOOR = {
    "contacts": {"frames": [], "bodies": False},
    "simulation": {"dt": 0.001, "integrator": "rk4", "limit_frequency": 0.0, "limit_damping_ratio": 0.0},
}


def rel(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


def pinocchio_errors(n: int) -> dict:
    model = dyn.rh1_model()
    data = model.create_data()
    pm = pin.buildModelFromUrdf(str(RH1_URDF), pin.JointModelFreeFlyer())
    pd = pm.createData()
    pq = np.array(list(range(7)) + [pm.idx_qs[pm.getJointId(j)] for j in model.joint_names])
    pv = np.array(list(range(6)) + [pm.idx_vs[pm.getJointId(j)] for j in model.joint_names])
    jid = [pm.getJointId("root_joint")] + [pm.getJointId(j) for j in model.joint_names]
    rng = np.random.default_rng(0)
    worst = dict.fromkeys(("poses", "com", "M", "g", "rnea", "aba+fext", "M eq.5", "eq.10"), 0.0)
    for _ in range(n):
        q = dyn.random_configuration(model, rng)
        v, a, tau = rng.normal(size=model.nv), rng.normal(size=model.nv), rng.normal(scale=20, size=model.nv)
        fext = rng.normal(scale=10.0, size=(model.nbodies, 6))
        qp, vp, ap, tp = np.zeros(28), np.zeros(27), np.zeros(27), np.zeros(27)
        qp[pq], vp[pv], ap[pv], tp[pv] = q, v, a, tau
        pin.forwardKinematics(pm, pd, qp)
        dyn.forward_kinematics(model, data, q)
        worst["poses"] = max(
            worst["poses"], max(rel(data.oMi[i], pd.oMi[int(j)].homogeneous) for i, j in enumerate(jid))
        )
        worst["com"] = max(worst["com"], rel(dyn.center_of_mass(model, data, q), pin.centerOfMass(pm, pd, qp)))
        Mp = pin.crba(pm, pd, qp)
        Mp = (np.triu(Mp) + np.triu(Mp, 1).T)[np.ix_(pv, pv)]
        worst["M"] = max(worst["M"], rel(dyn.crba(model, data, q), Mp))
        worst["M eq.5"] = max(worst["M eq.5"], rel(dyn.lagrangian_mass_matrix(model, data, q), Mp))
        worst["g"] = max(
            worst["g"], rel(dyn.gravity_torques(model, data, q), pin.computeGeneralizedGravity(pm, pd, qp)[pv])
        )
        taup = pin.rnea(pm, pd, qp, vp, ap)[pv]
        worst["rnea"] = max(worst["rnea"], rel(dyn.rnea(model, data, q, v, a), taup))
        worst["eq.10"] = max(worst["eq.10"], rel(dyn.lagrangian_inverse_dynamics(model, data, q, v, a), taup))
        forces = [pin.Force.Zero() for _ in range(pm.njoints)]
        for i, j in enumerate(jid):
            forces[int(j)] = pin.Force(fext[i])
        worst["aba+fext"] = max(
            worst["aba+fext"], rel(dyn.aba(model, data, q, v, tau, fext), pin.aba(pm, pd, qp, vp, tp, forces)[pv])
        )
    return worst


def conservation() -> dict:
    out = {}
    model = dyn.load_model(RH1_URDF, gravity=(0.0, 0.0, 0.0))
    sim = dyn.Simulator(model, config=NO_FLOOR)
    rng = np.random.default_rng(32)
    sim.reset(dyn.random_configuration(model, rng, base_range=0.2), rng.normal(scale=0.5, size=model.nv))
    P0, L0 = sim.momentum()
    wp = wl = 0.0
    for _ in range(100):
        sim.step(0.002 * model.effort_limit * rng.normal(size=model.njoints), n_substeps=20)
        P, L = sim.momentum()
        wp = max(wp, np.linalg.norm(P - P0) / np.linalg.norm(P0))
        wl = max(wl, np.linalg.norm(L - L0) / np.linalg.norm(L0))
    out["momentum P (2 s, RK4 1 ms, zero g)"] = wp
    out["momentum L (2 s, RK4 1 ms, zero g)"] = wl
    model = dyn.rh1_model()
    sim = dyn.Simulator(model, config=NO_FLOOR)
    rng = np.random.default_rng(33)
    sim.reset(dyn.random_configuration(model, rng, base_range=0.2), rng.normal(scale=0.5, size=model.nv))
    E0 = sim.total_energy()
    worst = 0.0
    for _ in range(50):
        sim.step(np.zeros(model.njoints), n_substeps=100)
        worst = max(worst, abs(sim.total_energy() - E0) / abs(E0))
    out["energy (5 s, RK4 1 ms, no damping)"] = worst
    return out


def floor() -> dict:
    sim = dyn.Simulator()
    sim.set_pd_gains(300.0, 15.0)
    sim.step(None, n_substeps=3000)
    mg = sim.model.total_mass * 9.81
    out = {
        "standing: Σf_z / mg − 1": sim.contact_force[:, 2].sum() / mg - 1.0,
        "standing: |ZMP − COG_xy| (m)": float(np.linalg.norm(sim.zmp()[:2] - sim.com()[:2])),
    }
    deepest = []
    for seed in range(5):
        sim = dyn.Simulator()
        rng = np.random.default_rng(35 + seed)
        sim.reset(v=np.concatenate([[0.1, 0.05, 0.0], rng.normal(scale=0.05, size=sim.model.nv - 3)]))
        d = 0.0
        for _ in range(150):
            sim.step(None, n_substeps=20)
            d = max(d, -sim.contact_positions()[:, 2].min())
        deepest.append(d)
    out["falling 3 s: deepest penetration over 5 falls (m)"] = max(deepest)
    return out


def convergence() -> dict:
    def run(integ: str, dt: float) -> np.ndarray:
        model = dyn.rh1_model()
        sim = dyn.Simulator(
            model, config={**NO_FLOOR, "simulation": {**NO_FLOOR["simulation"], "dt": dt, "integrator": integ}}
        )
        rng = np.random.default_rng(34)
        sim.reset(dyn.random_configuration(model, rng, base_range=0.2), rng.normal(scale=0.5, size=model.nv))
        sim.step(0.005 * model.effort_limit * rng.normal(size=model.njoints), n_substeps=round(0.4 / dt))
        return np.concatenate([sim.q, sim.v])

    ref = run("rk4", 1e-4)
    out = {}
    for integ, dts in (("euler", (4e-3, 2e-3, 1e-3)), ("rk4", (2e-3, 1e-3, 5e-4))):
        e = [np.abs(run(integ, dt) - ref).max() for dt in dts]
        out[f"{integ} observed order"] = [round(float(np.log2(e[k] / e[k + 1])), 2) for k in range(2)]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=100)
    args = ap.parse_args()
    print(f"Max normwise relative error against Pinocchio {pin.__version__} over {args.states} random states:")
    for k, v in pinocchio_errors(args.states).items():
        print(f"  {k:<10} {v:.1e}")
    print("Conservation (relative drift):")
    for k, v in conservation().items():
        print(f"  {k:<40} {v:.1e}")
    print("Floor:")
    for k, v in floor().items():
        print(f"  {k:<50} {v:+.2e}")
    print("Convergence (0.4 s free flight against RK4 at 0.1 ms):")
    for k, v in convergence().items():
        print(f"  {k:<22} {v}")


if __name__ == "__main__":
    main()
