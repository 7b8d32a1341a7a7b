"""Screw-theory multibody dynamics of tree-shaped robots on a free-floating base.

Public API (Pinocchio's shape: a frozen ``Model``, a preallocated ``Data``, free
functions)::

    model = dynamics.rh1_model()            # or dynamics.load_model("robot.urdf")
    data = model.create_data()
    dynamics.forward_kinematics(model, data, q)       # data.oMi, data.oMf
    dynamics.center_of_mass(model, data, q)           # data.com
    dynamics.crba(model, data, q)                     # data.M (full, symmetric)
    dynamics.rnea(model, data, q, v, a)               # data.tau
    dynamics.lagrangian_mass_matrix(model, data, q)   # seed paper eq. 5

Layout: ``q = [x, y, z, qx, qy, qz, qw, θ…]``, ``v = [v_local, ω_local, θ̇…]``
(Pinocchio's free-flyer). See ``docs/dynamics.md``.
"""

from . import firstrun as _firstrun
from .aba import aba
from .configuration import difference, integrate, random_configuration
from .contact import ConfigError, FloorParams
from .crba import crba
from .kinematics import (
    body_jacobian,
    center_of_mass,
    forward_kinematics,
    frame_jacobian,
    frame_pose,
    jacobian_center_of_mass,
    spatial_jacobian,
)
from .lagrangian import (
    coriolis_matrix,
    lagrangian_inverse_dynamics,
    lagrangian_mass_matrix,
    potential_energy,
    potential_gradient,
)
from .model import Data, Geometry, Model, URDFError, load_model, load_model_from_string, rh1_model
from .rnea import gravity_torques, nonlinear_effects, rnea
from .simulator import BatchSimulator, SimConfig, SimulationDiverged, Simulator, kinetic_energy, momentum

_firstrun.install()  # one line on stderr when a first run compiles (dynamics.firstrun)

__all__ = [
    "BatchSimulator",
    "ConfigError",
    "Data",
    "FloorParams",
    "Geometry",
    "Model",
    "SimConfig",
    "SimulationDiverged",
    "Simulator",
    "URDFError",
    "aba",
    "body_jacobian",
    "center_of_mass",
    "coriolis_matrix",
    "crba",
    "difference",
    "forward_kinematics",
    "frame_jacobian",
    "frame_pose",
    "gravity_torques",
    "integrate",
    "jacobian_center_of_mass",
    "kinetic_energy",
    "lagrangian_inverse_dynamics",
    "lagrangian_mass_matrix",
    "load_model",
    "load_model_from_string",
    "momentum",
    "nonlinear_effects",
    "potential_energy",
    "potential_gradient",
    "random_configuration",
    "rh1_model",
    "rnea",
    "spatial_jacobian",
]
