"""Walking-pattern generation for Rh-1: footsteps → ZMP reference → cart-table preview control → COG.

Kajita et al., "Biped walking pattern generation by using preview control of Zero-Moment Point",
ICRA 2003, with Katayama et al.'s (1985) integral-form preview servo.

- :class:`GaitParams` (``configs/gait.yaml``), :class:`GaitConfigError`
- :func:`plan_footsteps` → :class:`FootstepPlan` (footsteps, ZMP reference, feet, contacts, phases)
- :class:`PreviewController`, :func:`preview_com` → :class:`CartTable` (COG and cart-table ZMP)

The whole-body reference (IK) lives in :mod:`rh1_env.gait.reference`; it is not imported here so
that this package needs only numpy, scipy and PyYAML.
"""

from .footsteps import Footstep, FootstepPlan, plan_footsteps
from .params import GaitConfigError, GaitParams
from .preview import CartTable, PreviewController, preview_com

__all__ = [
    "CartTable",
    "Footstep",
    "FootstepPlan",
    "GaitConfigError",
    "GaitParams",
    "PreviewController",
    "plan_footsteps",
    "preview_com",
]
