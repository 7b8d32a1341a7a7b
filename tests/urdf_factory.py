"""Random tree-shaped URDFs for testing the loader and the kernels on more than Rh-1."""

from __future__ import annotations

import numpy as np


def _fmt(x) -> str:
    return " ".join(f"{v:.17g}" for v in np.atleast_1d(x))


def _inertia(rng: np.random.Generator, mass: float) -> np.ndarray:
    """A valid inertia tensor: a random solid box, rotated."""
    a, b, c = rng.uniform(0.02, 0.4, 3)
    d = np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) * mass / 12.0
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return Q @ d @ Q.T


def random_tree_urdf(rng: np.random.Generator, n_links: int = 9, prismatic: bool = True,
                     fixed: bool = True, massless_leaf: bool = False) -> str:
    """A random tree: unaligned axes, rotated joint and inertial frames, fixed joints."""
    lines = ['<?xml version="1.0"?>', '<robot name="random_tree">']
    for k in range(n_links):
        lines.append(f'  <link name="link{k}">')
        if not (massless_leaf and k == n_links - 1):
            m = rng.uniform(0.2, 5.0)
            I = _inertia(rng, m)
            lines += [
                "    <inertial>",
                f'      <origin xyz="{_fmt(rng.uniform(-0.2, 0.2, 3))}" '
                f'rpy="{_fmt(rng.uniform(-np.pi, np.pi, 3))}"/>',
                f'      <mass value="{m:.17g}"/>',
                f'      <inertia ixx="{I[0, 0]:.17g}" ixy="{I[0, 1]:.17g}" ixz="{I[0, 2]:.17g}" '
                f'iyy="{I[1, 1]:.17g}" iyz="{I[1, 2]:.17g}" izz="{I[2, 2]:.17g}"/>',
                "    </inertial>",
            ]
        lines.append("  </link>")
    kinds = ["revolute", "revolute", "revolute"] + (["prismatic"] if prismatic else []) + (
        ["fixed"] if fixed else [])
    for k in range(1, n_links):
        parent = int(rng.integers(0, k))
        kind = kinds[int(rng.integers(0, len(kinds)))] if k > 1 else "revolute"
        if rng.random() < 0.5:
            axis = np.eye(3)[int(rng.integers(0, 3))] * rng.choice([-1.0, 1.0])
        else:
            axis = rng.normal(size=3)
            axis /= np.linalg.norm(axis)
        lines += [
            f'  <joint name="joint{k}" type="{kind}">',
            f'    <parent link="link{parent}"/>',
            f'    <child link="link{k}"/>',
            f'    <origin xyz="{_fmt(rng.uniform(-0.5, 0.5, 3))}" '
            f'rpy="{_fmt(rng.uniform(-np.pi, np.pi, 3))}"/>',
            f'    <axis xyz="{_fmt(axis)}"/>',
            '    <limit lower="-2" upper="2" effort="50" velocity="5"/>',
            "  </joint>",
        ]
    lines.append("</robot>")
    return "\n".join(lines)
