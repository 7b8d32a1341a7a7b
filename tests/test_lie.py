"""SO(3)/SE(3) algebra against scipy's matrix exponential and Rotation (independent oracles)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.spatial.transform import Rotation

from dynamics import lie

ANGLES = [0.0, 1e-12, 1e-9, 1e-6, 1e-4, 9e-3, 1.1e-2, 0.3, 1.0, 2.5, np.pi - 1e-3, np.pi - 1e-8]


def unit(rng: np.random.Generator) -> np.ndarray:
    w = rng.normal(size=3)
    return w / np.linalg.norm(w)


@pytest.mark.parametrize("theta", ANGLES)
def test_exp_so3_matches_matrix_exponential(theta: float) -> None:
    rng = np.random.default_rng(1)
    for _ in range(5):
        w = unit(rng) * theta
        np.testing.assert_allclose(lie.exp_so3(w), expm(lie.hat3(w)), atol=1e-12, rtol=0)


@pytest.mark.parametrize("theta", ANGLES)
def test_exp_se3_matches_matrix_exponential(theta: float) -> None:
    rng = np.random.default_rng(2)
    for _ in range(5):
        xi = np.concatenate([rng.normal(size=3), unit(rng) * theta])
        np.testing.assert_allclose(lie.exp_se3(xi), expm(lie.hat6(xi)), atol=1e-12, rtol=0)


@pytest.mark.parametrize("theta", ANGLES)
def test_log_exp_round_trips(theta: float) -> None:
    rng = np.random.default_rng(3)
    for _ in range(5):
        w = unit(rng) * theta
        np.testing.assert_allclose(lie.log_so3(lie.exp_so3(w)), w, atol=1e-10 if theta > 3 else 1e-12)
        xi = np.concatenate([rng.normal(size=3), w])
        np.testing.assert_allclose(lie.exp_se3(lie.log_se3(lie.exp_se3(xi))), lie.exp_se3(xi),
                                   atol=1e-12)
        if theta < 3.0:
            np.testing.assert_allclose(lie.log_se3(lie.exp_se3(xi)), xi, atol=1e-11)


def test_log_so3_at_pi_returns_an_axis_that_exponentiates_back() -> None:
    for axis in (np.array([1.0, 0, 0]), np.array([0, 1.0, 1.0]) / np.sqrt(2), np.array([-1.0, 2, 2]) / 3):
        R = lie.exp_so3(axis * np.pi)
        w = lie.log_so3(R)
        assert np.linalg.norm(w) == pytest.approx(np.pi, abs=1e-9)
        np.testing.assert_allclose(lie.exp_so3(w), R, atol=1e-12)


def test_hat_vee_inverse_each_other() -> None:
    rng = np.random.default_rng(4)
    w, xi = rng.normal(size=3), rng.normal(size=6)
    x = rng.normal(size=3)
    np.testing.assert_allclose(lie.hat3(w) @ x, np.cross(w, x))
    np.testing.assert_allclose(lie.vee3(lie.hat3(w)), w)
    np.testing.assert_allclose(lie.vee6(lie.hat6(xi)), xi)


def test_adjoint_conjugates_twists_and_inverse_is_inverse() -> None:
    rng = np.random.default_rng(5)
    for _ in range(10):
        g = lie.exp_se3(rng.normal(size=6))
        xi = rng.normal(size=6)
        lhs = lie.adjoint(g) @ xi
        rhs = lie.vee6(g @ lie.hat6(xi) @ np.linalg.inv(g))
        np.testing.assert_allclose(lhs, rhs, atol=1e-12)
        np.testing.assert_allclose(lie.inverse(g), np.linalg.inv(g), atol=1e-12)
        np.testing.assert_allclose(lie.adjoint(lie.inverse(g)), np.linalg.inv(lie.adjoint(g)), atol=1e-12)


def test_ad_is_the_lie_bracket() -> None:
    rng = np.random.default_rng(6)
    xi, eta = rng.normal(size=6), rng.normal(size=6)
    bracket = lie.hat6(xi) @ lie.hat6(eta) - lie.hat6(eta) @ lie.hat6(xi)
    np.testing.assert_allclose(lie.ad(xi) @ eta, lie.vee6(bracket), atol=1e-12)


def test_revolute_twist_fixes_points_on_its_axis() -> None:
    rng = np.random.default_rng(7)
    omega, point = unit(rng), rng.normal(size=3)
    g = lie.exp_se3(lie.revolute_twist(omega, point) * 0.7)
    for s in (-1.0, 0.0, 2.0):
        x = point + s * omega
        np.testing.assert_allclose(g[:3, :3] @ x + g[:3, 3], x, atol=1e-12)
    # and rotates other points by 0.7 rad about it
    x = point + np.cross(omega, unit(rng))
    y = g[:3, :3] @ x + g[:3, 3]
    np.testing.assert_allclose(y - point, Rotation.from_rotvec(0.7 * omega).apply(x - point), atol=1e-12)


def test_quaternion_and_rpy_match_scipy() -> None:
    rng = np.random.default_rng(8)
    for _ in range(20):
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        R = Rotation.from_quat(quat)  # scipy is (x, y, z, w) too
        np.testing.assert_allclose(lie.quat_to_rotation(quat), R.as_matrix(), atol=1e-12)
        back = lie.rotation_to_quat(R.as_matrix())
        assert min(np.abs(back - quat).max(), np.abs(back + quat).max()) < 1e-12
        rpy = rng.uniform(-np.pi, np.pi, 3)
        np.testing.assert_allclose(lie.rpy_to_rotation(rpy), Rotation.from_euler("xyz", rpy).as_matrix(),
                                   atol=1e-12)
