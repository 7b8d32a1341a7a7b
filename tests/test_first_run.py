"""First runs: what compiles, that it says so, and that the faster compile gives the same numbers.

The single-robot lane program (``Simulator``: lane 0 without the lane loops) must give a batch
lane's numbers bit for bit; the kernels compiled by worker processes must be the cache entries the
linking compile loads; a first run prints a progress line and a cached run prints nothing.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import dynamics as dyn
from dynamics import lanes

REPO = Path(__file__).resolve().parents[1]

TINY_URDF = """<robot name="tiny">
  <link name="base"><inertial><origin xyz="0 0 0"/><mass value="2.0"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/></inertial></link>
  <link name="a"><inertial><origin xyz="0 0 -0.1"/><mass value="1.0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial></link>
  <link name="b"><inertial><origin xyz="0 0 -0.1"/><mass value="0.5"/>
    <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.002"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0.1 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="10"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 -0.2"/>
    <axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="50" velocity="10"/></joint>
</robot>"""

# One process's first Euler step of the tiny robot; prints how many lane kernels it compiled itself.
SCRIPT = f"""
import numba.core.event as ev
import dynamics as dyn
own = []
class L(ev.Listener):
    def on_start(self, e):
        if e.data["dispatcher"].py_func.__name__.startswith("k_"):
            own.append(1)
    def on_end(self, e):
        pass
ev.register("numba:compile", L())
model = dyn.load_model_from_string('''{TINY_URDF}''')
sim = dyn.Simulator(model, config={{"contacts": {{"frames": [], "bodies": False}},
                                   "simulation": {{"integrator": "euler"}}}})
from dynamics import lanes
print("PENDING", lanes.compiling())  # the workers compile while this process goes on
sim.set_pd_gains(20.0, 1.0)
sim.step(None, 5, q_target=[0.3, -0.2])
print("OWN", len(own), "PENDING", lanes.compiling())
"""


@pytest.mark.parametrize(
    "cond",
    [
        "t4 > p9 or t4 < t5",
        "(t1 > t2 and not t3 == 0.0)",
        "w1 > 0.5 and t2 > 0.0 and t3 > 0.0",
        "w1 > 0.5 and not (t2 > 0.0 and t3 < -1.0)",
        "t1 == 2.0",
    ],
)
def test_conditions_without_short_circuits_are_the_same_booleans(cond: str) -> None:
    flat = lanes._flat(cond)
    assert " and " not in flat and " or " not in flat
    rng = np.random.default_rng(3)
    for _ in range(200):
        env = {
            k: float(rng.choice([-2.0, -1.0, 0.0, 0.5, 1.0, 2.0, np.nan, rng.normal()]))
            for k in ("t1", "t2", "t3", "t4", "t5", "p9", "w1")
        }
        assert bool(eval(flat, {}, env)) == bool(eval(cond, {}, env))  # our own generated conditions


def test_single_robot_program_gives_a_batch_lanes_numbers() -> None:
    """Simulator (the single program) against robots of a BatchSimulator (the 8-lane program), bit
    for bit: kicked, pushed, at the joint stops and saturating the motors, 60 substeps."""
    N = 3
    batch = dyn.BatchSimulator(N)
    batch.set_pd_gains(400.0, 20.0)
    m = batch.model
    rng = np.random.default_rng(8)
    q0 = batch.standing_configuration()
    v = rng.normal(scale=0.3, size=(N, m.nv))
    targets = q0[7:] + rng.normal(scale=0.6, size=(N, m.njoints))
    targets[2] = m.q_upper + 0.3  # beyond the stops
    tau = rng.normal(scale=80.0, size=(N, m.njoints))  # saturates some motors
    sims = []
    for k in range(N):
        batch.reset_robot(k, q0, v[k])
        s = dyn.Simulator()
        s.set_pd_gains(400.0, 20.0)
        s.reset(q0, v[k])
        sims.append(s)
    batch.push("torso", [60.0, -20.0, 0.0], duration=0.03, robots=slice(1, 2))
    sims[1].push("torso", [60.0, -20.0, 0.0], duration=0.03)
    for _ in range(3):
        batch.step(tau, 20, q_target=targets)
        for k, s in enumerate(sims):
            s.step(tau[k], 20, q_target=targets[k])
    assert sims[0].batch._lanes is not batch._lanes  # two programs: single and lanes
    for k, s in enumerate(sims):
        np.testing.assert_array_equal(s.state, batch.states[k])
        np.testing.assert_array_equal(s.contact_force, batch.contact_force[k])
        np.testing.assert_array_equal(s.batch.measurements[0], batch.measurements[k])


def test_first_run_compiles_in_workers_with_a_progress_line_and_a_cached_run_is_silent(tmp_path: Path) -> None:
    """A first run's kernels are compiled by worker processes started at construction (this process
    goes on meanwhile) and linked from numba's cache at the first step; a cached run is silent."""
    env = {
        **os.environ,
        "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
        "RH1_WALK_CACHE": str(tmp_path / "rh1"),
        "RH1_WALK_COMPILE_JOBS": "2",
    }
    env.pop("NUMBA_DISABLE_JIT", None)
    runs = [
        subprocess.run([sys.executable, "-c", SCRIPT], cwd=REPO, env=env, capture_output=True, text=True, timeout=600)
        for _ in range(2)
    ]
    for r in runs:
        assert r.returncode == 0, r.stderr
    first, second = runs
    assert "rh1-walk: compiling the substep kernels" in first.stderr
    assert "rh1-walk: compiled the substep kernels" in first.stderr
    mod = next(iter((tmp_path / "rh1" / "kernels").glob("lanes_*.py")))
    total = open(mod).read().count("\ndef k_")
    assert total > 0 and "PENDING True" in first.stdout  # construction returned while the workers compiled
    # every kernel came from the workers' cache entries, none was compiled again here, and the first
    # step waited for them
    assert "OWN 0 PENDING False" in first.stdout
    assert "rh1-walk:" not in second.stderr and "PENDING False" in second.stdout and "OWN 0" in second.stdout


@pytest.mark.parametrize("first", ["rh1_env.gait.online", "rh1_env.recorder", "dynamics"])
def test_numba_error_highlighting_is_off_whatever_is_imported_first(first: str) -> None:
    """The compile-time switch of ``dynamics.firstrun`` takes effect before numba's first import on every
    import path into the packages (a submodule of rh1_env imports numba before dynamics)."""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_DISABLE_ERROR_MESSAGE_HIGHLIGHTING"}
    code = f"import {first}\nimport numba.core.errors as e\nprint(type(e.termcolor()).__name__)"
    r = subprocess.run([sys.executable, "-c", code], cwd=REPO, env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "NOPColorScheme"
