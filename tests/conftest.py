"""Shared fixtures: the Rh-1 model and the same URDF loaded in Pinocchio; the substep kernels' compile
started at the session's start."""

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


def pytest_sessionstart(session: pytest.Session) -> None:
    """On a fresh cache, start compiling the default model's two lane programs (one robot; a batch) in
    their worker processes now (dynamics.lanes; a simulator's construction starts them, its first step
    waits for them), so that they use the core that the first tests' own compiles leave idle. With a
    warm cache this loads nothing and takes milliseconds; the tests' numbers do not depend on it."""
    dyn.BatchSimulator(1)
    dyn.BatchSimulator(2)
