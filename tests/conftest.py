"""Shared fixtures: the Rh-1 model and the same URDF loaded in Pinocchio."""

from __future__ import annotations

import pytest

import dynamics as dyn
from dynamics.model import RH1_URDF

from .pin_helpers import PinPair, make_pin_pair


@pytest.fixture(scope="session")
def rh1() -> dyn.Model:
    return dyn.rh1_model()


@pytest.fixture(scope="session")
def rh1_pin(rh1: dyn.Model) -> PinPair:
    return make_pin_pair(rh1, RH1_URDF.read_text())
