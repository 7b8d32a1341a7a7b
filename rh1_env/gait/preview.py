"""ZMP preview control of the cart-table model (Kajita et al., ICRA 2003; Katayama et al. 1985).

Cart-table model (Kajita 2003), one horizontal axis, state x = (c, ċ, c̈) of the centre of
gravity, input the jerk u, output the ZMP p = c − (z_c/g)·c̈. Discretised exactly for a piecewise-
constant jerk over dt:

    x_{k+1} = A x_k + B u_k,   p_k = C x_k,
    A = [[1, dt, dt²/2], [0, 1, dt], [0, 0, 1]],  B = [dt³/6, dt²/2, dt]ᵀ,  C = [1, 0, −z_c/g].

Preview servo (Katayama, Ohki, Inoue, Kato, "Design of an optimal controller for a discrete-time system
subject to previewable demand", Int. J. Control 41(3), 1985; as used by Kajita 2003). In
the incremental form the augmented state is x̃_k = (e_k, Δx_k), e_k = p_k − p^ref_k, input Δu_k:

    x̃_{k+1} = Ã x̃_k + B̃ Δu_k − Ĩ Δp^ref_{k+1},
    Ã = [[1, C A], [0, A]],  B̃ = [C B; B],  Ĩ = [1, 0, 0, 0]ᵀ,  Q̃ = diag(Qe, Qx),

minimising Σ Qe e² + Δxᵀ Qx Δx + R Δu². With P̃ the stabilising solution of the discrete algebraic
Riccati equation for (Ã, B̃, Q̃, R) and S = R + B̃ᵀP̃B̃:

    [Gi, Gx] = S⁻¹ B̃ᵀ P̃ Ã,    Ã_c = Ã − B̃ [Gi, Gx],
    Gp(j) = −S⁻¹ B̃ᵀ (Ã_cᵀ)^{j−1} P̃ Ĩ   (j = 1 … N; Gp(1) = −Gi because Ã Ĩ = Ĩ),

and summing the increments gives the control law in the form Kajita 2003 states it

    u_k = −Gi Σ_{i=0}^{k} e_i − Gx x_k − Σ_{j=1}^{N} Gp(j) p^ref_{k+j}.

Sign convention: Kajita's, where the preview gains Gp(j) are negative; then at rest on a constant
reference (c = p^ref, Σe = 0, u = 0) the gains satisfy Σ_{j≥1} Gp(j) = −Gx[0], exactly for an infinite
horizon and up to the (small, decayed) tail beyond N for a finite one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .footsteps import FootstepPlan

__all__ = ["CartTable", "PreviewController", "cart_table_matrices", "preview_com"]


def cart_table_matrices(dt: float, com_height: float, g: float = 9.81) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation (A (3,3), B (3,), C (3,)) of the cart-table model (Kajita 2003)."""
    A = np.array([[1.0, dt, 0.5 * dt * dt], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([dt**3 / 6.0, 0.5 * dt * dt, dt])
    C = np.array([1.0, 0.0, -com_height / g])
    return A, B, C


@dataclass(frozen=True)
class CartTable:
    """A cart-table trajectory on the time grid: COG position, velocity, acceleration and ZMP, each (T, 2) (x, y).

    ``zmp`` is the cart-table ZMP p = c − (z_c/g)·c̈ of the trajectory (not the reference).
    """

    com: np.ndarray
    com_vel: np.ndarray
    com_acc: np.ndarray
    zmp: np.ndarray


class PreviewController:
    """Katayama's integral-form preview servo for the cart-table model, with Kajita's (2003) sign convention.

    Parameters: sample time ``dt`` (s), table height ``com_height`` z_c (m), gravity ``g``,
    ``preview_time`` (s; N = round(preview_time/dt) preview samples), weights ``Qe`` on the ZMP error,
    ``Qx`` on the state increment (a scalar times I₃, or a (3, 3) matrix) and ``R`` on the jerk increment.

    Attributes: ``A`` (3,3), ``B`` (3,), ``C`` (3,) (see :func:`cart_table_matrices`); ``Gi`` (float),
    ``Gx`` (3,), ``Gp`` (N,) with ``Gp[j-1]`` = Gp(j) (negative), ``P`` (4,4) the Riccati solution,
    ``N`` the horizon in samples. The control law is u_k = −Gi Σe − Gx x_k − Σ_{j=1}^{N} Gp(j) p^ref_{k+j}.
    """

    def __init__(
        self,
        dt: float,
        com_height: float,
        g: float = 9.81,
        preview_time: float = 1.6,
        Qe: float = 1.0,
        Qx: float | np.ndarray = 0.0,
        R: float = 1e-6,
    ) -> None:
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0, got {dt}")
        if not com_height > 0.0:
            raise ValueError(f"com_height must be > 0, got {com_height}")
        if not g > 0.0:
            raise ValueError(f"g must be > 0, got {g}")
        if not preview_time >= dt:
            raise ValueError(f"preview_time must be >= dt, got {preview_time}")
        if not (Qe > 0.0 and R > 0.0):
            raise ValueError(f"Qe and R must be > 0, got Qe={Qe}, R={R}")
        self.dt = float(dt)
        self.com_height = float(com_height)
        self.g = float(g)
        self.preview_time = float(preview_time)
        self.N = max(1, round(preview_time / dt))
        self.A, self.B, self.C = cart_table_matrices(self.dt, self.com_height, self.g)

        Qx_m = np.asarray(Qx, dtype=float)
        Qx_m = Qx_m * np.eye(3) if Qx_m.ndim == 0 else Qx_m
        if Qx_m.shape != (3, 3):
            raise ValueError(f"Qx must be a scalar or a (3, 3) matrix, got shape {Qx_m.shape}")
        self.Qe, self.Qx, self.R = float(Qe), Qx_m, float(R)

        A, B, C = self.A, self.B[:, None], self.C[None, :]
        At = np.block([[np.ones((1, 1)), C @ A], [np.zeros((3, 1)), A]])
        Bt = np.vstack([C @ B, B])
        It = np.array([[1.0], [0.0], [0.0], [0.0]])
        Qt = np.zeros((4, 4))
        Qt[0, 0] = self.Qe
        Qt[1:, 1:] = Qx_m
        Rt = np.array([[self.R]])
        P = scipy.linalg.solve_discrete_are(At, Bt, Qt, Rt)
        S = float((Rt + Bt.T @ P @ Bt)[0, 0])
        K = (Bt.T @ P @ At)[0] / S  # (4,) = [Gi, Gx]
        Ac = At - Bt @ K[None, :]

        Gp = np.empty(self.N)
        Gp[0] = -K[0]
        X = -Ac.T @ P @ It  # −(Ã_cᵀ)^{j−1} P̃ Ĩ for j = 2
        row = Bt[:, 0] / S
        for j in range(1, self.N):
            Gp[j] = row @ X[:, 0]
            X = Ac.T @ X
        self.P = P
        self.Gi = float(K[0])
        self.Gx = K[1:].copy()
        self.Gp = Gp
        self.closed_loop = Ac

    def __repr__(self) -> str:
        return (
            f"PreviewController(dt={self.dt}, com_height={self.com_height}, g={self.g}, "
            f"preview_time={self.preview_time}, Qe={self.Qe}, R={self.R}; Gi={self.Gi:.6g}, N={self.N})"
        )

    def preview_terms(self, zmp_ref: np.ndarray) -> np.ndarray:
        """(T, 2) feed-forward Σ_{j=1}^{N} Gp(j) p^ref_{k+j}, the reference held at its last value past the end."""
        ref = np.asarray(zmp_ref, dtype=float)
        padded = np.concatenate([ref[1:], np.repeat(ref[-1:], self.N, axis=0)])  # padded[k + j - 1] = p_ref(k+j)
        win = np.lib.stride_tricks.sliding_window_view(padded, self.N, axis=0)[: len(ref)]  # (T, 2, N)
        return win @ self.Gp

    def run(self, zmp_ref: np.ndarray, x0: np.ndarray | None = None) -> CartTable:
        """Simulate the closed loop on a ZMP reference (T, 2); x and y are independent and use the same gains.

        ``x0`` (3, 2): initial (c, ċ, c̈) per axis (columns x, y); default: at rest at ``zmp_ref[0]``.
        Past the end of the reference, the preview window sees its last value. The loop runs in
        coordinates relative to ``zmp_ref[0]`` (the model is translation invariant), so the finite
        preview's tiny gain deficit Gx[0] + ΣGp does not act on the absolute position.
        Returns the sampled state x_k (k = 0 … T−1) and its cart-table ZMP C x_k.
        """
        ref = np.asarray(zmp_ref, dtype=float)
        if ref.ndim != 2 or ref.shape[1] != 2 or len(ref) == 0:
            raise ValueError(f"zmp_ref must have shape (T, 2) with T >= 1, got {ref.shape}")
        origin = ref[0].copy()
        rel = ref - origin
        if x0 is None:
            x = np.zeros((3, 2))
        else:
            x = np.array(x0, dtype=float)
            if x.shape != (3, 2):
                raise ValueError(f"x0 must have shape (3, 2) (rows c, ċ, c̈; columns x, y), got {x.shape}")
            x[0] -= origin
        ff = self.preview_terms(rel)
        T = len(ref)
        states = np.empty((T, 3, 2))
        A, B, C, Gx, Gi = self.A, self.B, self.C, self.Gx, self.Gi
        esum = np.zeros(2)
        for k in range(T):
            states[k] = x
            esum += C @ x - rel[k]
            u = -Gi * esum - Gx @ x - ff[k]
            x = A @ x + np.outer(B, u)
        com = states[:, 0] + origin
        zmp = np.einsum("kij,i->kj", states, C)  # (T, 2)
        return CartTable(com=com, com_vel=states[:, 1].copy(), com_acc=states[:, 2].copy(), zmp=zmp + origin)


def preview_com(plan: FootstepPlan, g: float = 9.81, **weights: float) -> CartTable:
    """COG of a footstep plan by preview control (dt, com_height, preview_time from ``plan.params``).

    Starts at rest above the initial ZMP reference; ``weights`` (Qe, Qx, R) are passed to
    :class:`PreviewController`.
    """
    p = plan.params
    ctrl = PreviewController(p.dt, p.com_height, g=g, preview_time=p.preview_time, **weights)
    return ctrl.run(plan.zmp_ref)
