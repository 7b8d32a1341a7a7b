"""The sim-to-sim cross-checks as numbers: our simulator and the MuJoCo backend on a drop onto the soles,
a PD stance, a sliding robot and a free fall, each beside its closed form (``docs/sim2sim.md``).

    python benchmarks/sim2sim_checks.py

The same scenarios are asserted in ``tests/test_mujoco_backend.py``; this prints the figures.
"""

from __future__ import annotations

import numpy as np

import dynamics as dyn
from rh1_env.core import leg_mask
from rh1_env.mujoco_sim import MujocoBatchSimulator

G, MASS = 9.81, 50.0


def sims(**floor) -> dict:
    out = {"ours": dyn.BatchSimulator(1), "mujoco": MujocoBatchSimulator(1)}
    for s in out.values():
        if floor:
            s.set_floor(**floor)
    return out


def stand(s, kp=2000.0, kd=40.0, lift=0.0, v=None):
    s.set_pd_gains(kp, kd)
    q = s.standing_configuration()
    q[2] += lift
    s.reset_robot(0, q, v)
    return q


def main() -> None:
    for K in (1.0e5, 5.0e4):
        print(f"drop from 2 cm onto the soles, PD holding home, 1.5 s, K_f = {K:g} N/m per point:")
        z = {}
        for name, s in sims(stiffness=K).items():
            q = stand(s, lift=0.02)
            for _ in range(75):
                s.step(None, 20, q[7:])
            z[name] = s.q[0, 2]
            sink = -s.sole_poses()[0, :, 2].mean()
            print(
                f"  {name:7s} pelvis z {z[name]:.6f} m   Σf_z / m g {s.measurements[0, 6] / (MASS * G):.5f}   "
                f"sole sink {1000 * sink:.4f} mm (closed form m g / (8 K_f) = {1000 * MASS * G / (8 * K):.4f} mm)"
            )
        print(f"  pelvis height difference {1000 * abs(z['ours'] - z['mujoco']):.4f} mm")
    leg = leg_mask(dyn.rh1_model())
    qs = {}
    for name, s in sims().items():
        q = stand(s, np.where(leg, 2000.0, 300.0), np.where(leg, 40.0, 6.0))
        for _ in range(100):
            s.step(None, 20, q[7:])
        qs[name] = s.q[0].copy()
    a, b = qs["ours"], qs["mujoco"]
    print(
        f"PD stance 2 s (env gains): pelvis position Δ {1000 * np.abs(a[:3] - b[:3]).max():.4f} mm, "
        f"quaternion Δ {np.abs(a[3:7] - b[3:7]).max():.2e}, joints Δ {np.abs(a[7:] - b[7:]).max():.2e} rad"
    )
    for mu in (0.05, 0.1):  # μ h below the sole's half-length: the robot slides without rocking
        for name, s in sims(friction=mu).items():
            v = np.zeros(27)
            v[0] = 0.4
            q = stand(s, v=v)
            x = []
            for _ in range(250):
                s.step(None, 1, q[7:])
                x.append(s.com()[0, 0])
            vx = np.diff(x) / s.dt
            t = np.arange(len(vx)) * s.dt
            sel = (t > 0.05) & (t < 0.2)
            decel = -np.polyfit(t[sel], vx[sel], 1)[0]
            print(
                f"slide at 0.4 m/s, μ = {mu}: {name:7s} deceleration {decel:.4f} m/s² (μ g = {mu * G:.4f}), "
                f"{100 * (decel / (mu * G) - 1):+.2f} %"
            )
    for name, s in sims().items():
        stand(s, 0.0, 0.0, lift=1.0)
        z0 = s.com()[0, 2]
        n, h = 300, s.dt
        s.step(None, n)
        dz = z0 - s.com()[0, 2]
        print(
            f"free fall 0.3 s: {name:7s} drop {dz:.9f} m; Euler's discrete closed form g h² n(n+1)/2 = "
            f"{G * h * h * n * (n + 1) / 2:.9f}; ½ g t² = {0.5 * G * (n * h) ** 2:.9f}"
        )
    for name, s in sims().items():
        q = stand(s)
        x0 = s.sole_poses()[0, :, 0].copy()
        s.push("pelvis", [20.0, 0.0, 0.0], duration=2.0)
        for _ in range(100):
            s.step(None, 20, q[7:])
        creep = 1000 * (s.sole_poses()[0, 0, 0] - x0[0])
        print(f"standing under a 20 N push for 2 s: {name:7s} sole creep {creep:.4f} mm")


if __name__ == "__main__":
    main()
