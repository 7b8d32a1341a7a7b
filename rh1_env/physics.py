"""The simulator interface the environment cores talk to, and the backends behind it.

:class:`PhysicsBackend` is everything :class:`rh1_env.core.WalkCore` and
:class:`rh1_env.command_core.CommandCore` (and ``agents.eval_v1``) ask of the physics: reset a robot,
step N robots with PD targets and feed-forward torques, the measurements (COG, ZMP, foot forces, sole
poses, contacts), pushes and floor parameters. Two backends implement it:

- ``"ours"``: :class:`dynamics.BatchSimulator` (screw-theory ABA, spring-damper floor; ``docs/simulator.md``);
- ``"mujoco"``: :class:`rh1_env.mujoco_sim.MujocoBatchSimulator` (MuJoCo from the same URDF, our floor's
  stiffness, damping and friction mapped onto its contact model; ``docs/sim2sim.md``). MuJoCo is imported
  only when this backend is built.

``make_simulator(backend, N, config=…)`` builds one. Layouts shared by both: ``states`` rows
``[q | v | …]`` in Pinocchio's free-flyer layout (``docs/simulator.md``), ``measurements`` rows in the
``dynamics.simulator.MEAS_*`` layout.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

import dynamics as dyn

Array = NDArray[np.float64]
BACKENDS = ("ours", "mujoco")


@runtime_checkable
class PhysicsBackend(Protocol):
    """N robots of one model on a floor (module doc)."""

    model: dyn.Model
    num_robots: int
    dt: float
    floor: dyn.FloorParams
    states: Array  # (N, state size): q (nq), v (nv), backend-specific rest
    measurements: Array  # (N, MEAS_FEET + 7 nfeet): COG, ZMP, Σ f_z, foot forces, sole poses
    applied_torque: Array  # (N, njoints): the motors' torque of the last substep, after the effort clamp
    time: Array  # (N,) s since each robot's reset

    @property
    def q(self) -> Array: ...

    @property
    def v(self) -> Array: ...

    def set_pd_gains(self, kp: Array | float, kd: Array | float) -> None: ...

    def set_floor(self, **fields: float | str) -> dyn.FloorParams: ...

    def reset_robot(self, k: int, q: Array, v: Array | None = None) -> None: ...

    def reset_robot_on_floor(self, k: int, q: Array, v: Array | None = None) -> Array: ...

    def step(self, tau: Array | None = None, n_substeps: int = 1, q_target: Array | None = None) -> NDArray: ...

    def push(
        self, body: str | int, force: Array, torque: Array = ..., duration: float = ..., robots: Any = None
    ) -> None: ...

    def com(self) -> Array: ...

    def zmp(self) -> Array: ...

    def foot_forces(self) -> Array: ...

    def sole_poses(self) -> Array: ...

    def in_contact(self) -> NDArray: ...

    def non_foot_contact(self) -> NDArray: ...


def make_simulator(
    backend: str, num_robots: int, config: str | Path | dict | dyn.SimConfig | None = None, parallel: bool = True
) -> PhysicsBackend:
    """A backend of ``num_robots`` robots: ``"ours"`` or ``"mujoco"`` (module doc)."""
    if backend == "ours":
        return dyn.BatchSimulator(num_robots, config=config, parallel=parallel)
    if backend == "mujoco":
        from .mujoco_sim import MujocoBatchSimulator

        return MujocoBatchSimulator(num_robots, config=config, parallel=parallel)
    raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")


__all__ = ["BACKENDS", "PhysicsBackend", "make_simulator"]
