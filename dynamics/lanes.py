"""SIMD substeps for batches: the Euler pipeline generated for one model, eight robots per lane block.

:class:`~dynamics.simulator.BatchSimulator` spends its time in the substep loop
(contact → ABA → integrate). Written per robot, that loop is scalar code; written
across robots it is data-parallel: every robot of a batch runs the same
instructions on its own numbers. This module writes the substep *across robots*:

* **Structure of arrays.** A block of ``LC = 8`` robots keeps every scalar of the
  substep (q, v, each body's V, c, Î, p̂, U, D, world pose, friction anchors …) in one
  *slot* of 8 consecutive doubles, one per robot, in a single array ``W`` of
  ``n_slots × 8``. Each stage is a loop ``for l in range(nl)`` over the block's
  robots whose body reads and writes slots at constant offsets, which LLVM's loop
  vectorizer turns into 4-wide AVX2/AVX-512 instructions (no aliasing doubt: every
  offset is a compile-time constant of one array).
* **Specialised to the model.** The generator knows the tree: joint types, axes,
  link offsets and inertias are constants of the generated source, so products
  with the zeros and ones of an axis-aligned joint (a rotation about e_z has five
  nonzero entries) vanish at generation time instead of being computed.
* **Branch-free.** Effort clamps, joint stops, contact, stick/slip and the
  divergence check are selects, so all lanes run the same instructions; sin and
  cos are a Cody–Waite reduction and the minimax polynomials of fdlibm's kernels
  (≤ 1 ulp on the reduced range) so that they vectorize too.

The physics is exactly the scalar pipeline's (:mod:`dynamics.simulator`): joint
torques (PD, effort clamp, stops, implicit damping), ABA pass 1 (Park–Bobrow–Ploen
eqs. 2, 22; seed paper eq. 16), world poses (paper eq. 8), the floor (paper §IV-B
with the Coulomb cone of :mod:`dynamics.contact`), pushes, ABA passes 2–3
(Featherstone 2008 §7.3 and §9.2 in PBP notation), semi-implicit Euler on SE(3)
(MLS eq. 2.36). Results agree with the scalar kernels to rounding (tests bound the
difference); a robot's numbers do not depend on its lane or on the batch size
(the vector body and its scalar remainder run the same operations).

The generated source is written once per model and configuration to the kernel
cache (``$RH1_WALK_CACHE/kernels`` or ``~/.cache/rh1_walk/kernels``), named by its
hash, and compiled by numba with ``cache=True``, so later runs load machine code.
RK4 batches run the scalar kernels.
"""

from __future__ import annotations

import ast
import atexit
import hashlib
import importlib.util
import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from .model import (
    JOINT_PRISMATIC,
    KIN_AXIS,
    KIN_G6,
    KIN_H,
    KIN_MASS,
    KIN_POS,
    KIN_ROT,
    TOPO_AXIS,
    TOPO_IQ,
    TOPO_IV,
    TOPO_PARENT,
    TOPO_TYPE,
    Model,
)

LC = 8  # robots per lane block

# fdlibm's reduction constants and kernel coefficients (k_sin.c, k_cos.c, e_rem_pio2.c).
_INVPIO2 = 6.36619772367581382433e-01
_PIO2_1 = 1.57079632673412561417e00
_PIO2_1T = 6.07710050650619224932e-11
_S = (-1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04,
      2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10)
_C = (4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05,
      -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11)

# Runtime parameters P (shared by all robots of a batch).
P_DT = 0
P_MAXSPEED = 1
P_FLOOR = 2  # 7 entries in FP_* order (dynamics.contact)
P_JOINT = 9  # JP_COLS entries per joint (dynamics.simulator)


# ---------------------------------------------------------------------------
# A tiny symbolic scalar: a constant folded at generation time, or a local of the generated code.


class _E:
    __slots__ = ("c", "v")

    def __init__(self, c: float | None = None, v: str | None = None) -> None:
        self.c = c
        self.v = v

    def __str__(self) -> str:
        if self.v is not None:
            return self.v
        return f"({self.c!r})" if self.c < 0 or math.copysign(1.0, self.c) < 0 else repr(self.c)

    def is_c(self, x: float | None = None) -> bool:
        return self.v is None and (x is None or self.c == x)

    def __add__(self, o):
        o = _e(o)
        if self.is_c() and o.is_c():
            return _E(self.c + o.c)
        if o.is_c(0.0):
            return self
        if self.is_c(0.0):
            return o
        return _F.tmp(f"{self} + {o}")

    __radd__ = __add__

    def __sub__(self, o):
        o = _e(o)
        if self.is_c() and o.is_c():
            return _E(self.c - o.c)
        if o.is_c(0.0):
            return self
        if self.is_c(0.0):
            return -o
        return _F.tmp(f"{self} - {o}")

    def __rsub__(self, o):
        return _e(o) - self

    def __mul__(self, o):
        o = _e(o)
        if self.is_c() and o.is_c():
            return _E(self.c * o.c)
        for a, b in ((self, o), (o, self)):
            if a.is_c(0.0):
                return _E(0.0)
            if a.is_c(1.0):
                return b
            if a.is_c(-1.0):
                return -b
        return _F.tmp(f"{self} * {o}")

    __rmul__ = __mul__

    def __truediv__(self, o):
        o = _e(o)
        if self.is_c() and o.is_c():
            return _E(self.c / o.c)
        if o.is_c(1.0):
            return self
        return _F.tmp(f"{self} / {o}")

    def __rtruediv__(self, o):
        return _e(o) / self

    def __neg__(self):
        if self.is_c():
            return _E(-self.c)
        return _F.tmp(f"-{self}")


def _e(x) -> _E:
    return x if isinstance(x, _E) else _E(float(x))


def _sqrt(x: _E) -> _E:
    return _E(math.sqrt(x.c)) if x.is_c() else _F.tmp(f"math.sqrt({x})")


def _sel(cond: str, a, b) -> _E:
    """``a if cond else b``; in the single-robot program a call of the generated module's ``sel``
    (LLVM inlines it into a select).

    A conditional expression would be two basic blocks and a phi in numba's IR, and numba's passes
    (SSA reconstruction, rewrites, type inference) grow with the number of blocks: the calls halve
    the compile time of the select-heavy kernels (joint torques, contact, commit) for the same
    machine code."""
    if _SELECT_CALLS:
        return _F.tmp(f"sel({_flat(cond)}, {_e(a)}, {_e(b)})")
    return _F.tmp(f"{_e(a)} if {cond} else {_e(b)}")


# The single-robot program writes selects as sel() calls (fast to compile, no loop to vectorize);
# the lane programs keep conditional expressions: their kernels are optimized (and vectorized)
# before sel would be inlined, and measured 10-15 % slower with the calls.
_SELECT_CALLS = False


def _flat(cond: str) -> str:
    """``cond`` without short-circuits: ``and``/``or`` of comparisons become ``&``/``|`` of the same
    (side-effect free) comparisons, the same booleans without a basic block per operand."""

    def gen(n: ast.AST) -> str:
        if isinstance(n, ast.BoolOp):
            op = " & " if isinstance(n.op, ast.And) else " | "
            return op.join(f"({gen(v)})" for v in n.values)
        if isinstance(n, ast.UnaryOp) and isinstance(n.op, ast.Not):
            return f"not ({gen(n.operand)})"
        return ast.unparse(n)

    return gen(ast.parse(cond, mode="eval").body)


class _Fn:
    """One generated kernel: ``def name(W, P, nl)`` with a loop over the block's lanes."""

    def __init__(self, name: str, doc: str) -> None:
        self.name = name
        self.doc = doc
        self.pre: list[str] = []
        self.body: list[str] = []
        self.loaded: dict[int, _E] = {}
        self.params: dict[int, _E] = {}
        self.n = 0
        self.guard: list[str] = []  # statements before the lane loop (may return early)

    def tmp(self, code: str) -> _E:
        name = f"t{self.n}"
        self.n += 1
        self.body.append(f"{name} = {code}")
        return _E(v=name)

    def load(self, slot: int) -> _E:
        e = self.loaded.get(slot)
        if e is None:
            e = _E(v=f"w{slot}")
            self.body.append(f"w{slot} = W[{slot * LC} + l]")
            self.loaded[slot] = e
        return e

    def param(self, k: int) -> _E:
        e = self.params.get(k)
        if e is None:
            e = _E(v=f"p{k}")
            self.pre.append(f"p{k} = P[{k}]")
            self.params[k] = e
        return e

    def store(self, slot: int, e) -> None:
        e = _e(e)
        self.body.append(f"W[{slot * LC} + l] = {e}")
        self.loaded[slot] = e

    def source(self, single: bool = False) -> str:
        """The kernel's source; ``single``: for one robot (lane 0 only, straight-line code, no lane loop)."""
        lines = ["@njit(cache=True, fastmath=FM, error_model='numpy')", f"def {self.name}(W, P, nl):",
                 f'    """{self.doc}"""']
        lines += ["    " + s for s in self.pre]
        lines += ["    " + s for s in self.guard]
        if single:
            lines.append("    l = 0")
            lines += ["    " + s for s in self.body]
        else:
            lines.append("    for l in range(nl):")
            lines += ["        " + s for s in self.body] or ["        pass"]
        return "\n".join(lines) + "\n"


_F: _Fn = None  # the kernel being generated (the operators of _E emit into it)


def _sincos(x: _E) -> tuple[_E, _E]:
    """sin x, cos x: x = k π/2 + r (Cody–Waite, two parts), fdlibm's kernels on |r| ≤ π/4, quadrant by selects."""
    k = _F.tmp(f"np.floor({x} * {_INVPIO2!r} + 0.5)")
    r = (x - k * _PIO2_1) - k * _PIO2_1T
    z = r * r
    s = r + (r * z) * (_S[0] + z * (_S[1] + z * (_S[2] + z * (_S[3] + z * (_S[4] + z * _S[5])))))
    hz = 0.5 * z
    w = 1.0 - hz
    c = w + (((1.0 - w) - hz) + z * (z * (_C[0] + z * (_C[1] + z * (_C[2] + z * (_C[3] + z * (_C[4] + z * _C[5])))))))
    qd = k - 4.0 * _F.tmp(f"np.floor({k} * 0.25)")
    ns, nc = -s, -c
    sin = _sel(f"{qd} == 0.0", s, _sel(f"{qd} == 1.0", c, _sel(f"{qd} == 2.0", ns, nc)))
    cos = _sel(f"{qd} == 0.0", c, _sel(f"{qd} == 1.0", ns, _sel(f"{qd} == 2.0", nc, s)))
    return sin, cos


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _matvec(R, x):
    return tuple(R[r][0] * x[0] + R[r][1] * x[1] + R[r][2] * x[2] for r in range(3))


def _matTvec(R, x):
    return tuple(R[0][c] * x[0] + R[1][c] * x[1] + R[2][c] * x[2] for c in range(3))


_SYM = [[0] * 6 for _ in range(6)]
_k = 0
for _r in range(6):
    for _c in range(_r, 6):
        _SYM[_r][_c] = _SYM[_c][_r] = _k
        _k += 1


class LaneProgram:
    """The generated source of one model and contact set, and its slot layout."""

    def __init__(self, model: Model, groups: np.ndarray, group_sphere: np.ndarray, cp_local: np.ndarray,
                 cp_foot: np.ndarray, single: bool = False) -> None:
        self.model = model
        self.single = bool(single)  # one robot: kernels without the lane loop (lane 0 of the same layout)
        topo = model.topology
        self.nb = nb = model.nbodies
        self.nq, self.nv, self.nj = model.nq, model.nv, model.njoints
        self.nc = int(cp_local.shape[0])
        for i in range(1, nb):
            if topo[i, TOPO_IQ] != 6 + i or topo[i, TOPO_IV] != 5 + i:
                raise ValueError("lane kernels need body i to carry joint i − 1 (one coordinate per joint)")
        self.groups = np.asarray(groups)
        self.group_sphere = np.asarray(group_sphere)
        self.cp_local = np.asarray(cp_local)
        # Foot groups get generated, vectorized code; the other links' spheres (touching only in a
        # fall) share one scalar routine, which keeps the generated source small.
        foot = np.asarray(cp_foot)
        self.foot_groups = [g for g in range(self.groups.shape[0])
                            if np.any(foot[self.groups[g, 1] : self.groups[g, 2]] >= 0)]
        self.n_slots = 0
        alloc = self._alloc
        self.SQ, self.SV = alloc(self.nq), alloc(self.nv)
        self.SAN = alloc(3 * self.nc)  # anchors (2 nc) then touching (nc), as in the flat state
        self.STC = self.SAN + 2 * self.nc
        self.SQN, self.SVN = alloc(self.nq), alloc(self.nv)  # the substep's new q, v
        self.STF, self.SQT = alloc(self.nj), alloc(self.nj)  # feed-forward torque, PD target
        self.STAU, self.SARM, self.SAPP = alloc(self.nj), alloc(self.nj), alloc(self.nj)
        self.SPT, self.STIME, self.SACT, self.SSTAT, self.SBAD = alloc(1), alloc(1), alloc(1), alloc(1), alloc(1)
        self.SWR = alloc(12 * nb)  # world pose per body: R (9), p (3)
        self.SFX = alloc(6 * nb)  # external wrench per body (body frame)
        self.SVB = [self.SV] + [alloc(6) for _ in range(1, nb)]  # body twists (the base's is v)
        self.SCB = [None] + [alloc(6) for _ in range(1, nb)]  # c_i
        self.SPB = [alloc(6) for _ in range(nb)]  # p̂_i
        self.SIB = [alloc(21) for _ in range(nb)]  # Î_i (upper triangle)
        self.SUB = [None] + [alloc(8) for _ in range(1, nb)]  # U (6), D, u
        self.SAB = [alloc(6) for _ in range(nb)]  # V̇_i (free-fall frame)
        self.others = [g for g in range(self.groups.shape[0]) if g not in self.foot_groups]
        self.SCL = alloc(len(self.others))  # bounding-sphere clearance of each non-foot group, per lane
        self.SWAS = alloc(len(self.others))  # lane 0: that group was near the floor at the last substep
        self.SRL: list[int | None] = [None]  # local rotation: (sin, cos) or 9 entries; prismatic: p (3)
        self.children = [[] for _ in range(nb)]
        for i in range(1, nb):
            self.children[topo[i, TOPO_PARENT]].append(i)
            if topo[i, TOPO_TYPE] == JOINT_PRISMATIC:
                self.SRL.append(alloc(3))
            elif topo[i, TOPO_AXIS] >= 0:
                self.SRL.append(alloc(2))
            else:
                self.SRL.append(alloc(9))
        self.kernels: list[_Fn] = []
        self._contrib = [False] * nb  # Î_i has had a child's contribution added (else it is G_i)
        self._generate()

    def _alloc(self, n: int) -> int:
        s = self.n_slots
        self.n_slots += n
        return s

    # -- model pieces as symbols --------------------------------------------------
    def _G(self, i):
        g = self.model.body_kin[i, KIN_G6 : KIN_G6 + 36]
        return [[_E(float(g[6 * r + c])) for c in range(6)] for r in range(6)]

    def _S(self, i):
        return [_E(float(x)) for x in self.model.body_kin[i, KIN_AXIS : KIN_AXIS + 6]]

    def _rot_local(self, i):
        """R_{λ,i}(θ) = X_i e^{[A_i]θ} (Park–Bobrow–Ploen 1995, eq. 2) from the pass-1 slots."""
        topo, kin = self.model.topology, self.model.body_kin[i]
        if topo[i, TOPO_TYPE] == JOINT_PRISMATIC:
            return [[_E(float(kin[KIN_ROT + 3 * r + c])) for c in range(3)] for r in range(3)]
        k = topo[i, TOPO_AXIS]
        s0 = self.SRL[i]
        if k >= 0:
            s, c = _F.load(s0), _F.load(s0 + 1)
            R = [[_E(0.0) for _ in range(3)] for _ in range(3)]
            a, b = (k + 1) % 3, (k + 2) % 3
            R[k][k] = _E(1.0)
            R[a][a] = c
            R[b][b] = c
            R[a][b] = -s
            R[b][a] = s
            return R
        return [[_F.load(s0 + 3 * r + c) for c in range(3)] for r in range(3)]

    def _pos_local(self, i):
        topo, kin = self.model.topology, self.model.body_kin[i]
        if topo[i, TOPO_TYPE] == JOINT_PRISMATIC:
            return [_F.load(self.SRL[i] + r) for r in range(3)]
        return [_E(float(kin[KIN_POS + r])) for r in range(3)]

    def _world(self, i):
        s = self.SWR + 12 * i
        R = [[_F.load(s + 3 * r + c) for c in range(3)] for r in range(3)]
        return R, [_F.load(s + 9 + r) for r in range(3)]

    def _begin(self, name: str, doc: str) -> None:
        global _F
        _F = _Fn(name, doc)
        self.kernels.append(_F)

    # -- the stages ---------------------------------------------------------------------
    def _generate(self) -> None:
        global _SELECT_CALLS
        _SELECT_CALLS = self.single
        try:
            self._stages()
        finally:
            _SELECT_CALLS = False

    def _stages(self) -> None:
        self._joint_torques()
        self._pass1_base()
        for i in range(1, self.nb):
            self._pass1(i)
        self._world_poses()
        for g in self.foot_groups:
            self._contact_group(g)
        if self.others:
            self._clearance()
        for i in range(self.nb - 1, 0, -1):
            self._pass2(i)
        self._base_solve()
        for i in range(1, self.nb):
            self._pass3(i)
        self._integrate()
        self._commit()

    def _joint_torques(self) -> None:
        self._begin("k_joint", "τ = clamp(τ_ff + k_p (q* − q) − k_d θ̇) − damping θ̇ + stop; armature h·d.")
        act = _F.load(self.SACT)
        dt = _F.param(P_DT)
        _F.store(self.SBAD, 0.0)
        for j in range(self.nj):
            pj = P_JOINT + 8 * j
            eff, damp, kp, kd0, lo, up, klim, dlim = (_F.param(pj + k) for k in range(8))
            qd = _F.load(self.SV + 6 + j)
            th = _F.load(self.SQ + 7 + j)
            u0 = _F.load(self.STF + j) + kp * (_F.load(self.SQT + j) - th) - kd0 * qd
            nlim = -eff
            u = _sel(f"{u0} > {eff}", eff, _sel(f"{u0} < {nlim}", nlim, u0))
            kd = _sel(f"{u0} > {eff} or {u0} < {nlim}", 0.0, kd0)
            _F.store(self.SAPP + j, _sel(f"{act} > 0.5", u, _F.load(self.SAPP + j)))
            d = kd + damp
            t = u - damp * qd
            t_up = t - (klim * (th - up) + dlim * qd)
            t_lo = t - (klim * (th - lo) + dlim * qd)
            d_lim = d + dlim
            _F.store(self.STAU + j, _sel(f"{th} > {up}", t_up, _sel(f"{th} < {lo}", t_lo, t)))
            _F.store(self.SARM + j, dt * _sel(f"{th} > {up} or {th} < {lo}", d_lim, d))

    def _gyro(self, i, V):
        """p̂_i = −ad_{V_i}ᵀ G_i V_i = (ω × P, v × P + ω × L), (P, L) = G_i V_i (seed paper eq. 16)."""
        G = self._G(i)
        PL = [sum((G[r][c] * V[c] for c in range(6)), _E(0.0)) for r in range(6)]
        v, w, Pm, L = V[:3], V[3:], PL[:3], PL[3:]
        a = _cross(w, Pm)
        b = _cross(v, Pm)
        c = _cross(w, L)
        return [a[0], a[1], a[2], b[0] + c[0], b[1] + c[1], b[2] + c[2]]

    def _pass1_base(self) -> None:
        self._begin("k_p1_0", "Base pose R(quat) (normalised), p; p̂_0 (seed paper eq. 16).")
        q = [_F.load(self.SQ + k) for k in range(7)]
        x, y, z, w = q[3], q[4], q[5], q[6]
        n = _sqrt(x * x + y * y + z * z + w * w)
        x, y, z, w = x / n, y / n, z / n, w / n
        R = (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w),
             2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w),
             2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y))
        for k in range(9):
            _F.store(self.SWR + k, R[k])
        for k in range(3):
            _F.store(self.SWR + 9 + k, q[k])
        V = [_F.load(self.SV + k) for k in range(6)]
        for k, e in enumerate(self._gyro(0, V)):
            _F.store(self.SPB[0] + k, e)
        for k in range(6 * self.nb):
            _F.store(self.SFX + k, 0.0)

    def _pass1(self, i: int) -> None:
        self._begin(f"k_p1_{i}", f"Body {i}: T_(λ,i) (PBP eq. 2), V_i = Ad V_λ + A θ̇ (PBP eq. 22), c_i, p̂_i.")
        topo, kin = self.model.topology, self.model.body_kin[i]
        th = _F.load(self.SQ + 6 + i)
        qd = _F.load(self.SV + 5 + i)
        k = topo[i, TOPO_AXIS]
        s0 = self.SRL[i]
        if topo[i, TOPO_TYPE] == JOINT_PRISMATIC:
            a = [float(kin[KIN_AXIS + r]) for r in range(3)]
            for r in range(3):
                rot = [float(kin[KIN_ROT + 3 * r + c]) for c in range(3)]
                _F.store(s0 + r, kin[KIN_POS + r] + (rot[0] * a[0] + rot[1] * a[1] + rot[2] * a[2]) * th)
        elif k >= 0:
            s, c = _sincos(th)
            _F.store(s0, s * float(kin[KIN_AXIS + 3 + k]))
            _F.store(s0 + 1, c)
        else:
            wx, wy, wz = (float(kin[KIN_AXIS + 3 + r]) for r in range(3))
            s, c = _sincos(th)
            c1 = 1.0 - c
            E = [[1.0 + c1 * (wx * wx - 1.0), c1 * wx * wy - s * wz, c1 * wx * wz + s * wy],
                 [c1 * wx * wy + s * wz, 1.0 + c1 * (wy * wy - 1.0), c1 * wy * wz - s * wx],
                 [c1 * wx * wz - s * wy, c1 * wy * wz + s * wx, 1.0 + c1 * (wz * wz - 1.0)]]
            for r in range(3):
                rot = [float(kin[KIN_ROT + 3 * r + cc]) for cc in range(3)]
                for cc in range(3):
                    _F.store(s0 + 3 * r + cc, rot[0] * E[0][cc] + rot[1] * E[1][cc] + rot[2] * E[2][cc])
        R, p = self._rot_local(i), self._pos_local(i)
        lam = topo[i, TOPO_PARENT]
        Vl = [_F.load(self.SVB[lam] + r) for r in range(6)]
        u = [Vl[r] - e for r, e in enumerate(_cross(p, Vl[3:]))]
        S = self._S(i)
        s = [S[r] * qd for r in range(6)]
        vv = [e + s[r] for r, e in enumerate(_matTvec(R, u))]
        ww = [e + s[3 + r] for r, e in enumerate(_matTvec(R, Vl[3:]))]
        V = vv + ww
        for r in range(6):
            _F.store(self.SVB[i] + r, V[r])
        a = _cross(ww, s[:3])
        b = _cross(vv, s[3:])
        cw = _cross(ww, s[3:])
        for r, e in enumerate([a[0] + b[0], a[1] + b[1], a[2] + b[2], cw[0], cw[1], cw[2]]):
            _F.store(self.SCB[i] + r, e)
        for r, e in enumerate(self._gyro(i, V)):
            _F.store(self.SPB[i] + r, e)

    def _world_poses(self) -> None:
        """World pose of each body: R_w,i = R_w,λ R_λ,i, p_w,i = R_w,λ p_λ,i + p_w,λ (paper eq. 8)."""
        topo = self.model.topology
        per = 6
        for start in range(1, self.nb, per):
            self._begin(f"k_world_{start}", "World poses of bodies (paper eq. 8).")
            for i in range(start, min(start + per, self.nb)):
                Rl, pl = self._world(topo[i, TOPO_PARENT])
                R, p = self._rot_local(i), self._pos_local(i)
                s = self.SWR + 12 * i
                for r in range(3):
                    for c in range(3):
                        _F.store(s + 3 * r + c, Rl[r][0] * R[0][c] + Rl[r][1] * R[1][c] + Rl[r][2] * R[2][c])
                    _F.store(s + 9 + r, pl[r] + Rl[r][0] * p[0] + Rl[r][1] * p[1] + Rl[r][2] * p[2])

    def _contact_group(self, g: int) -> None:
        """The floor on one body's contact spheres (paper §IV-B; Coulomb cone, :func:`dynamics.contact.point_force`)."""
        b, c0, c1 = (int(x) for x in self.groups[g])
        self._begin(f"k_contact_{g}", f"Floor forces on body {b}'s spheres {c0}..{c1 - 1}, their body wrench.")
        h = _F.param(P_FLOOR + 1)
        # One test per lane on the group's bounding sphere: with every lane clear of the floor the
        # spheres only lose their touching flags (dynamics.simulator.contact_wrenches).
        gx, gy, gz, gr = (float(x) for x in self.group_sphere[g])
        s, a = self.SWR + 12 * b, self.SACT
        cz = (f"W[{(s + 6) * LC} + l] * {gx!r} + W[{(s + 7) * LC} + l] * {gy!r} + W[{(s + 8) * LC} + l] * {gz!r}"
              f" + W[{(s + 11) * LC} + l]")
        _F.guard += ["near = False", "for l in range(nl):", f"    if {cz} - {gr!r} <= p{P_FLOOR + 1}:",
                     "        near = True", "if not near:", "    for l in range(nl):",
                     f"        if W[{a * LC} + l] > 0.5:"]
        _F.guard += [f"            W[{(self.STC + c) * LC} + l] = 0.0" for c in range(c0, c1)]
        _F.guard += ["    return"]
        act = _F.load(self.SACT)
        model, kf, kd, mu, kt, dtt = (_F.param(P_FLOOR + k) for k in (0, 2, 3, 4, 5, 6))
        R, pw = self._world(b)
        V = [_F.load(self.SVB[b] + r) for r in range(6)]
        wx, wy, wz = V[3], V[4], V[5]
        fe = [_F.load(self.SFX + 6 * b + r) for r in range(6)]
        for c in range(c0, c1):
            cx, cy, cz, rho = (float(x) for x in self.cp_local[c])
            rx = cx - rho * R[2][0]
            ry = cy - rho * R[2][1]
            rz = cz - rho * R[2][2]
            r = (rx, ry, rz)
            pz = R[2][0] * rx + R[2][1] * ry + R[2][2] * rz + pw[2]
            px = R[0][0] * rx + R[0][1] * ry + R[0][2] * rz + pw[0]
            py = R[1][0] * rx + R[1][1] * ry + R[1][2] * rz + pw[1]
            bv = [V[k] + e for k, e in enumerate(_cross((wx, wy, wz), r))]
            vx, vy, vz = _matvec(R, bv)
            depth = h - pz
            fz0 = kf * depth - kd * vz
            touch = f"{depth} > 0.0 and {fz0} > 0.0"
            ax, ay, tc = _F.load(self.SAN + 2 * c), _F.load(self.SAN + 2 * c + 1), _F.load(self.STC + c)
            ex = _sel(f"{tc} > 0.5", px - ax, 0.0)
            ey = _sel(f"{tc} > 0.5", py - ay, 0.0)
            fxc = -kt * ex - dtt * vx
            fyc = -kt * ey - dtt * vy
            ft = _sqrt(fxc * fxc + fyc * fyc)
            limit = mu * fz0
            slip = f"{ft} > {limit}"
            sc = _sel(slip, limit / ft, 1.0)
            paper = f"{model} == 0.0"  # MODEL_PAPER
            fx = _sel(touch, _sel(paper, -kd * vx, fxc * sc), 0.0)
            fy = _sel(touch, _sel(paper, -kd * vy, fyc * sc), 0.0)
            fz = _sel(touch, fz0, 0.0)
            slipping = f"({slip} and not {paper})"
            # anchors: set at touch-down, dragged along on slip; flag cleared at lift-off
            new = f"{act} > 0.5 and {touch}"
            down = f"{tc} < 0.5"
            _F.store(self.SAN + 2 * c, _sel(new, _sel(down, px, _sel(slipping, px + fx / kt, ax)), ax))
            _F.store(self.SAN + 2 * c + 1, _sel(new, _sel(down, py, _sel(slipping, py + fy / kt, ay)), ay))
            _F.store(self.STC + c, _sel(f"{act} > 0.5", _sel(touch, 1.0, 0.0), tc))
            gx, gy, gz = _matTvec(R, (fx, fy, fz))
            tq = _cross(r, (gx, gy, gz))
            fe = [fe[0] + gx, fe[1] + gy, fe[2] + gz, fe[3] + tq[0], fe[4] + tq[1], fe[5] + tq[2]]
        for r in range(6):
            _F.store(self.SFX + 6 * b + r, fe[r])

    def _clearance(self) -> None:
        self._begin("k_clear", "Height of each non-foot group's bounding sphere above the floor (the cull test).")
        h = _F.param(P_FLOOR + 1)
        for k, g in enumerate(self.others):
            b = int(self.groups[g, 0])
            R, p = self._world(b)
            gx, gy, gz, gr = (float(x) for x in self.group_sphere[g])
            _F.store(self.SCL + k, R[2][0] * gx + R[2][1] * gy + R[2][2] * gz + p[2] - gr - h)

    def _Ihat(self, i, contributed):
        if contributed[i]:
            return [[_F.load(self.SIB[i] + _SYM[r][c]) for c in range(6)] for r in range(6)]
        return self._G(i)

    def _pass2(self, i: int) -> None:
        self._begin(f"k_p2_{i}", f"Body {i}, ABA pass 2: Iᵃ, pᵃ; Î_λ += Xᵀ Iᵃ X, p̂_λ += Xᵀ pᵃ (Featherstone §7.3).")
        topo = self.model.topology
        j = i - 1
        I6 = self._Ihat(i, self._contrib)
        p = [_F.load(self.SPB[i] + r) - _F.load(self.SFX + 6 * i + r) for r in range(6)]
        S = self._S(i)
        U = [sum((I6[r][c] * S[c] for c in range(6)), _E(0.0)) for r in range(6)]
        D = _F.load(self.SARM + j) + sum((S[r] * U[r] for r in range(6)), _E(0.0))
        u = _F.load(self.STAU + j) - sum((S[r] * p[r] for r in range(6)), _E(0.0))
        _F.store(self.SBAD, _F.load(self.SBAD) + _sel(f"{D} > 0.0", 0.0, 1.0))
        su = self.SUB[i]
        for r in range(6):
            _F.store(su + r, U[r])
        _F.store(su + 6, D)
        _F.store(su + 7, u)
        inv_d = 1.0 / D
        Ia = [[None] * 6 for _ in range(6)]
        for r in range(6):
            ur = U[r] * inv_d
            for c in range(r, 6):
                Ia[r][c] = Ia[c][r] = I6[r][c] - ur * U[c]
        cc = [_F.load(self.SCB[i] + r) for r in range(6)]
        uid = u * inv_d
        pa = []
        for r in range(6):
            acc = p[r] + U[r] * uid
            for c in range(6):
                acc = acc + Ia[r][c] * cc[c]
            pa.append(acc)
        # X = Ad_{T⁻¹} = [[Rᵀ, −Rᵀ p̂], [0, Rᵀ]] (MLS eq. 2.58); Xᵀ Iᵃ X on the upper triangle.
        R, pp = self._rot_local(i), self._pos_local(i)
        RT = [[R[c][r] for c in range(3)] for r in range(3)]
        phat = [[_E(0.0), -pp[2], pp[1]], [pp[2], _E(0.0), -pp[0]], [-pp[1], pp[0], _E(0.0)]]
        B = [[-(RT[r][0] * phat[0][c] + RT[r][1] * phat[1][c] + RT[r][2] * phat[2][c]) for c in range(3)]
             for r in range(3)]
        Z3 = _E(0.0)
        X = [RT[r] + B[r] for r in range(3)] + [[Z3, Z3, Z3] + RT[r] for r in range(3)]
        Y = [[sum((Ia[r][k] * X[k][c] for k in range(6)), _E(0.0)) for c in range(6)] for r in range(6)]
        lam = topo[i, TOPO_PARENT]
        Il = self._Ihat(lam, self._contrib)
        for r in range(6):
            for c in range(r, 6):
                z = sum((X[k][r] * Y[k][c] for k in range(6)), _E(0.0))
                _F.store(self.SIB[lam] + _SYM[r][c], Il[r][c] + z)
        self._contrib[lam] = True
        # p̂_λ += Xᵀ pᵃ: f_λ = R f, τ_λ = R τ + p × f_λ
        f = _matvec(R, pa[:3])
        t = [e + x for e, x in zip(_matvec(R, pa[3:]), _cross(pp, f), strict=True)]
        for r, e in enumerate(list(f) + t):
            _F.store(self.SPB[lam] + r, _F.load(self.SPB[lam] + r) + e)

    def _base_solve(self) -> None:
        self._begin("k_base", "Î_0 V̇_0 = −p̂_0 (Cholesky); base acceleration + Rᵀ g; v' = v + h q̈ (Featherstone §9.2).")
        I6 = self._Ihat(0, self._contrib)
        b = [-(_F.load(self.SPB[0] + r) - _F.load(self.SFX + r)) for r in range(6)]
        L = [[None] * 6 for _ in range(6)]
        bad = _F.load(self.SBAD)
        for r in range(6):
            for c in range(r + 1):
                acc = I6[r][c]
                for k in range(c):
                    acc = acc - L[r][k] * L[c][k]
                if r == c:
                    bad = bad + _sel(f"{acc} > 0.0", 0.0, 1.0)
                    L[r][r] = _sqrt(acc)
                else:
                    L[r][c] = acc / L[c][c]
        _F.store(self.SBAD, bad)
        x = [None] * 6
        for r in range(6):
            acc = b[r]
            for k in range(r):
                acc = acc - L[r][k] * x[k]
            x[r] = acc / L[r][r]
        for r in range(5, -1, -1):
            acc = x[r]
            for k in range(r + 1, 6):
                acc = acc - L[k][r] * x[k]
            x[r] = acc / L[r][r]
        for k in range(6):
            _F.store(self.SAB[0] + k, x[k])
        R, _ = self._world(0)
        g = [float(e) for e in self.model.gravity]
        dt = _F.param(P_DT)
        for k in range(6):
            qdd = x[k] + ((R[0][k] * g[0] + R[1][k] * g[1] + R[2][k] * g[2]) if k < 3 else 0.0)
            _F.store(self.SVN + k, _F.load(self.SV + k) + dt * qdd)

    def _pass3(self, i: int) -> None:
        self._begin(f"k_p3_{i}", f"Body {i}, ABA pass 3: V̇' = X V̇_λ + c, θ̈ = (u − Uᵀ V̇')/D, V̇_i = V̇' + A θ̈; θ̇ += h θ̈.")
        topo = self.model.topology
        lam = topo[i, TOPO_PARENT]
        R, p = self._rot_local(i), self._pos_local(i)
        al = [_F.load(self.SAB[lam] + r) for r in range(6)]
        u = [al[r] - e for r, e in enumerate(_cross(p, al[3:]))]
        a = list(_matTvec(R, u)) + list(_matTvec(R, al[3:]))
        su = self.SUB[i]
        acc = _F.load(su + 7)
        for k in range(6):
            a[k] = a[k] + _F.load(self.SCB[i] + k)
            acc = acc - _F.load(su + k) * a[k]
        thdd = acc / _F.load(su + 6)
        if self.children[i]:
            S = self._S(i)
            for k in range(6):
                _F.store(self.SAB[i] + k, a[k] + S[k] * thdd)
        dt = _F.param(P_DT)
        _F.store(self.SVN + 5 + i, _F.load(self.SV + 5 + i) + dt * thdd)

    def _integrate(self) -> None:
        self._begin("k_integrate", "q' = q ⊕ h v': base g e^{(h v_b)^} (MLS eq. 2.36) on the quaternion, θ + h θ̇.")
        dt = _F.param(P_DT)
        v = [_F.load(self.SVN + k) for k in range(6)]
        q = [_F.load(self.SQ + k) for k in range(7)]
        vx, vy, vz = dt * v[0], dt * v[1], dt * v[2]
        wx, wy, wz = dt * v[3], dt * v[4], dt * v[5]
        t2 = wx * wx + wy * wy + wz * wz
        t = _sqrt(t2)
        s_h, c_h = _sincos(0.5 * t)
        s_t, c_t = _sincos(t)
        small = f"{t} < 1e-2"
        t4 = t2 * t2
        half = _sel(small, 0.5 - t2 / 48.0 + t4 / 3840.0, s_h / t)
        ch = _sel(small, 1.0 - t2 / 8.0 + t4 / 384.0, c_h)
        a = _sel(small, 0.5 - t2 / 24.0 + t4 / 720.0, (1.0 - c_t) / t2)
        b = _sel(small, 1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0, (t - s_t) / (t2 * t))
        cvec = _cross((wx, wy, wz), (vx, vy, vz))
        dvec = _cross((wx, wy, wz), cvec)
        lx, ly, lz = (e + a * cc + b * d for e, cc, d in zip((vx, vy, vz), cvec, dvec, strict=True))
        x, y, z, w = q[3], q[4], q[5], q[6]
        n = _sqrt(x * x + y * y + z * z + w * w)
        x, y, z, w = x / n, y / n, z / n, w / n
        R = ((1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)),
             (2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)),
             (2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)))
        for r in range(3):
            _F.store(self.SQN + r, q[r] + R[r][0] * lx + R[r][1] * ly + R[r][2] * lz)
        ex, ey, ez = half * wx, half * wy, half * wz
        nx = w * ex + x * ch + y * ez - z * ey
        ny = w * ey - x * ez + y * ch + z * ex
        nz = w * ez + x * ey - y * ex + z * ch
        nw = w * ch - x * ex - y * ey - z * ez
        m = _sqrt(nx * nx + ny * ny + nz * nz + nw * nw)
        for k, e in enumerate((nx, ny, nz, nw)):
            _F.store(self.SQN + 3 + k, e / m)
        for j in range(self.nj):
            _F.store(self.SQN + 7 + j, _F.load(self.SQ + 7 + j) + dt * _F.load(self.SVN + 6 + j))

    def _commit(self) -> None:
        self._begin("k_commit", "Divergence check (finite, |q| ≤ 1e6, |v| ≤ max_speed) and the state update, per lane.")
        ms = _F.param(P_MAXSPEED)
        dt = _F.param(P_DT)
        ok = _E(1.0)
        for k in range(self.nq):
            x = _F.load(self.SQN + k)
            ok = _sel(f"abs({x}) <= 1e6", ok, 0.0)
        for k in range(self.nv):
            x = _F.load(self.SVN + k)
            ok = _sel(f"abs({x}) <= {ms}", ok, 0.0)
        act, bad = _F.load(self.SACT), _F.load(self.SBAD)
        commit = f"({act} > 0.5 and {bad} == 0.0 and {ok} > 0.5)"
        for k in range(self.nq):
            _F.store(self.SQ + k, _sel(commit, _F.load(self.SQN + k), _F.load(self.SQ + k)))
        for k in range(self.nv):
            _F.store(self.SV + k, _sel(commit, _F.load(self.SVN + k), _F.load(self.SV + k)))
        st = _F.load(self.SSTAT)
        _F.store(self.SSTAT, _sel(f"{act} > 0.5 and not {commit}", _sel(f"{bad} > 0.0", 5.0, 6.0), st))
        _F.store(self.SACT, _sel(commit, 1.0, 0.0))
        pt = _F.load(self.SPT)
        _F.store(self.SPT, _sel(f"{commit} and {pt} > 0.0", pt - dt, pt))
        tm = _F.load(self.STIME)
        _F.store(self.STIME, _sel(commit, tm + dt, tm))

    # -- the module -------------------------------------------------------------------
    def source(self) -> str:
        names = [k.name for k in self.kernels]
        pre = [n for n in names if n.startswith(("k_joint", "k_p1_", "k_world_", "k_clear"))]
        contacts = [n for n in names if n.startswith("k_contact_")]
        post = [n for n in names if n not in pre and n not in contacts]
        nq, nv, nc, nj, nb = self.nq, self.nv, self.nc, self.nj, self.nb
        out = [
            '"""Generated by dynamics.lanes for one model and contact set: do not edit (see that module)."""',
            "import math",
            "import numpy as np",
            "from numba import njit, prange",
            "FM = False  # no FMA contraction: the vector body and its scalar remainder round alike",
            f"LC = {LC}",
            "",
        ]
        if self.single:
            out.append(_SEL)
        out += [k.source(self.single) for k in self.kernels]
        calls = "\n".join(f"        {n}(W, P, nl)" for n in pre + contacts)
        others = self.others
        if others:
            calls += f"""
        for k in range({len(others)}):
            near = False
            for l in range(nl):
                if not W[({self.SCL} + k) * LC + l] > 0.0:
                    near = True
            g = OTHERS[k]
            if near:
                contact_scalar(W, P, nl, g)
                W[({self.SWAS} + k) * LC] = 1.0
            elif W[({self.SWAS} + k) * LC] > 0.0:
                for l in range(nl):
                    if W[{self.SACT * LC} + l] > 0.5:
                        for c in range(GROUPS[g, 1], GROUPS[g, 2]):
                            W[({self.STC} + c) * LC + l] = 0.0
                W[({self.SWAS} + k) * LC] = 0.0"""
        calls2 = "\n".join(f"        {n}(W, P, nl)" for n in post)
        out.append(_CONTACT_SCALAR.format(PF=P_FLOOR, SWR=self.SWR, SFX=self.SFX, SACT=self.SACT, STC=self.STC,
                                          SAN=self.SAN))
        out.append(f'''
@njit(cache=True, fastmath=FM, error_model='numpy')
def push_block(W, push, r0, nl):
    """Pushes: a world-frame wrench at a body's COG, as a body wrench (dynamics.simulator.push_wrenches)."""
    for l in range(nl):
        if not (W[{self.SPT * LC} + l] > 0.0 and W[{self.SACT * LC} + l] > 0.5):
            continue
        for b in range({nb}):
            fx, fy, fz = push[r0 + l, b, 0], push[r0 + l, b, 1], push[r0 + l, b, 2]
            tx, ty, tz = push[r0 + l, b, 3], push[r0 + l, b, 4], push[r0 + l, b, 5]
            if fx == 0.0 and fy == 0.0 and fz == 0.0 and tx == 0.0 and ty == 0.0 and tz == 0.0:
                continue
            s = ({self.SWR} + 12 * b) * LC + l
            R0, R1, R2 = W[s], W[s + LC], W[s + 2 * LC]
            R3, R4, R5 = W[s + 3 * LC], W[s + 4 * LC], W[s + 5 * LC]
            R6, R7, R8 = W[s + 6 * LC], W[s + 7 * LC], W[s + 8 * LC]
            cx, cy, cz = COM[b, 0], COM[b, 1], COM[b, 2]
            gx = R0 * fx + R3 * fy + R6 * fz
            gy = R1 * fx + R4 * fy + R7 * fz
            gz = R2 * fx + R5 * fy + R8 * fz
            f = ({self.SFX} + 6 * b) * LC + l
            W[f] += gx
            W[f + LC] += gy
            W[f + 2 * LC] += gz
            W[f + 3 * LC] += R0 * tx + R3 * ty + R6 * tz + cy * gz - cz * gy
            W[f + 4 * LC] += R1 * tx + R4 * ty + R7 * tz + cz * gx - cx * gz
            W[f + 5 * LC] += R2 * tx + R5 * ty + R8 * tz + cx * gy - cy * gx


@njit(cache=True, fastmath=FM, error_model='numpy')
def run_block(blk, WS, P, n_sub, states, tau_seq, target_seq, push, push_time, sim_time, applied, status):
    """n_sub Euler substeps of the robots of lane block blk (the stages of dynamics.simulator, across lanes)."""
    W = WS[blk]
    N = states.shape[0]
    r0 = blk * LC
    nl = min(LC, N - r0)
    for l in range(nl):
        r = r0 + l
        for k in range({nq}):
            W[({self.SQ} + k) * LC + l] = states[r, k]
        for k in range({nv}):
            W[({self.SV} + k) * LC + l] = states[r, {nq} + k]
        for k in range({3 * nc}):
            W[({self.SAN} + k) * LC + l] = states[r, {nq + nv} + k]
        for j in range({nj}):
            W[({self.SAPP} + j) * LC + l] = applied[r, j]
        W[{self.SPT * LC} + l] = push_time[r]
        W[{self.STIME * LC} + l] = sim_time[r]
        W[{self.SACT * LC} + l] = 1.0
        W[{self.SSTAT * LC} + l] = 0.0
    for k in range({len(self.others)}):
        W[({self.SWAS} + k) * LC] = 1.0
    chunks = tau_seq.shape[0]
    last = -1
    for sub in range(n_sub):
        chunk = sub * chunks // n_sub
        if chunk != last:
            for l in range(nl):
                for j in range({nj}):
                    W[({self.STF} + j) * LC + l] = tau_seq[chunk, r0 + l, j]
                    W[({self.SQT} + j) * LC + l] = target_seq[chunk, r0 + l, j]
            last = chunk
{calls}
        pushing = False
        for l in range(nl):
            if W[{self.SPT * LC} + l] > 0.0:
                pushing = True
        if pushing:
            push_block(W, push, r0, nl)
{calls2}
    for l in range(nl):
        r = r0 + l
        for k in range({nq}):
            states[r, k] = W[({self.SQ} + k) * LC + l]
        for k in range({nv}):
            states[r, {nq} + k] = W[({self.SV} + k) * LC + l]
        for k in range({3 * nc}):
            states[r, {nq + nv} + k] = W[({self.SAN} + k) * LC + l]
        for j in range({nj}):
            applied[r, j] = W[({self.SAPP} + j) * LC + l]
        push_time[r] = W[{self.SPT * LC} + l]
        sim_time[r] = W[{self.STIME * LC} + l]
        status[r] = int(W[{self.SSTAT * LC} + l])


@njit(cache=True, fastmath=FM, error_model='numpy')
def run_serial(WS, P, n_sub, states, tau_seq, target_seq, push, push_time, sim_time, applied, status):
    for blk in range(WS.shape[0]):
        run_block(blk, WS, P, n_sub, states, tau_seq, target_seq, push, push_time, sim_time, applied, status)


@njit(cache=True, fastmath=FM, error_model='numpy', parallel=True)
def run_parallel(WS, P, n_sub, states, tau_seq, target_seq, push, push_time, sim_time, applied, status):
    for blk in prange(WS.shape[0]):  # prange's index is uint64: run_block gets run_serial's int64 signature
        run_block(np.int64(blk), WS, P, n_sub, states, tau_seq, target_seq, push, push_time, sim_time, applied, status)
''')
        kin = self.model.body_kin
        com = kin[:, KIN_H : KIN_H + 3] / np.maximum(kin[:, KIN_MASS : KIN_MASS + 1], 1e-300)
        com[kin[:, KIN_MASS] <= 0.0] = 0.0
        rows = ", ".join("(" + ", ".join(repr(float(x)) for x in row) + ")" for row in com)
        out.insert(6, f"COM = np.array([{rows}])")
        out.insert(7, "GROUPS = " + _array_literal(self.groups.astype(np.int64).reshape(-1, 3), "np.int64"))
        out.insert(8, "GSPHERE = " + _array_literal(self.group_sphere.astype(float).reshape(-1, 4), "np.float64"))
        out.insert(9, "CPL = " + _array_literal(self.cp_local.astype(float).reshape(-1, 4), "np.float64"))
        out.insert(10, "OTHERS = np.array([" + ", ".join(str(g) for g in self.others) + "], dtype=np.int64)")
        out.insert(10, "VSLOT = np.array([" + ", ".join(str(x) for x in self.SVB) + "])")
        return "\n".join(out) + "\n"


_SEL = '''
@njit(cache=True, fastmath=FM, error_model='numpy')
def sel(c, a, b):
    """a if c else b (a select once LLVM inlines it)."""
    return a if c else b
'''

_CONTACT_SCALAR = '''
@njit(cache=True, fastmath=FM, error_model='numpy')
def contact_scalar(W, P, nl, g):
    """The floor on one group of spheres, lane by lane (dynamics.simulator.contact_wrenches, paper §IV-B)."""
    h, model, kf, kd = P[{PF} + 1], P[{PF}], P[{PF} + 2], P[{PF} + 3]
    mu, kt, dtt = P[{PF} + 4], P[{PF} + 5], P[{PF} + 6]
    b, c0, c1 = GROUPS[g, 0], GROUPS[g, 1], GROUPS[g, 2]
    sw = ({SWR} + 12 * b) * LC
    sv = VSLOT[b] * LC
    sf = ({SFX} + 6 * b) * LC
    for l in range(nl):
        act = W[{SACT} * LC + l] > 0.5
        R0, R1, R2 = W[sw + l], W[sw + LC + l], W[sw + 2 * LC + l]
        R3, R4, R5 = W[sw + 3 * LC + l], W[sw + 4 * LC + l], W[sw + 5 * LC + l]
        R6, R7, R8 = W[sw + 6 * LC + l], W[sw + 7 * LC + l], W[sw + 8 * LC + l]
        p0, p1, p2 = W[sw + 9 * LC + l], W[sw + 10 * LC + l], W[sw + 11 * LC + l]
        if R6 * GSPHERE[g, 0] + R7 * GSPHERE[g, 1] + R8 * GSPHERE[g, 2] + p2 - GSPHERE[g, 3] > h:
            if act:
                for c in range(c0, c1):
                    W[({STC} + c) * LC + l] = 0.0
            continue
        v0, v1, v2 = W[sv + l], W[sv + LC + l], W[sv + 2 * LC + l]
        wx, wy, wz = W[sv + 3 * LC + l], W[sv + 4 * LC + l], W[sv + 5 * LC + l]
        for c in range(c0, c1):
            rho = CPL[c, 3]
            rx = CPL[c, 0] - rho * R6
            ry = CPL[c, 1] - rho * R7
            rz = CPL[c, 2] - rho * R8
            pz = R6 * rx + R7 * ry + R8 * rz + p2
            ta = ({SAN} + 2 * c) * LC + l
            tt = ({STC} + c) * LC + l
            if pz >= h:
                if act:
                    W[tt] = 0.0
                continue
            px = R0 * rx + R1 * ry + R2 * rz + p0
            py = R3 * rx + R4 * ry + R5 * rz + p1
            bx = v0 + wy * rz - wz * ry
            by = v1 + wz * rx - wx * rz
            bz = v2 + wx * ry - wy * rx
            vx = R0 * bx + R1 * by + R2 * bz
            vy = R3 * bx + R4 * by + R5 * bz
            vz = R6 * bx + R7 * by + R8 * bz
            fz = kf * (h - pz) - kd * vz
            if fz <= 0.0:
                if act:
                    W[tt] = 0.0
                continue
            slip = False
            if model == 0.0:
                fx, fy = -kd * vx, -kd * vy
            else:
                if W[tt] > 0.5:
                    ex, ey = px - W[ta], py - W[ta + LC]
                else:
                    ex, ey = 0.0, 0.0
                fx = -kt * ex - dtt * vx
                fy = -kt * ey - dtt * vy
                ft = math.sqrt(fx * fx + fy * fy)
                limit = mu * fz
                if ft > limit:
                    s = limit / ft
                    fx, fy, slip = fx * s, fy * s, True
            if act:
                if W[tt] < 0.5:
                    W[ta], W[ta + LC], W[tt] = px, py, 1.0
                elif slip:
                    W[ta], W[ta + LC] = px + fx / kt, py + fy / kt
            gx = R0 * fx + R3 * fy + R6 * fz
            gy = R1 * fx + R4 * fy + R7 * fz
            gz = R2 * fx + R5 * fy + R8 * fz
            W[sf + l] += gx
            W[sf + LC + l] += gy
            W[sf + 2 * LC + l] += gz
            W[sf + 3 * LC + l] += ry * gz - rz * gy
            W[sf + 4 * LC + l] += rz * gx - rx * gz
            W[sf + 5 * LC + l] += rx * gy - ry * gx
'''


def _array_literal(a: np.ndarray, dtype: str) -> str:
    """Source text of a 2-D array (exact: repr of each entry)."""
    if a.shape[0] == 0:
        return f"np.zeros((0, {a.shape[1]}), dtype={dtype})"
    rows = ", ".join("(" + ", ".join(repr(x) for x in row) + ")" for row in a.tolist())
    return f"np.array([{rows}], dtype={dtype})"


def kernel_dir() -> Path:
    """Where generated kernels live: ``$RH1_WALK_CACHE/kernels``, default ``~/.cache/rh1_walk/kernels``."""
    root = os.environ.get("RH1_WALK_CACHE")
    base = Path(root) if root else Path.home() / ".cache" / "rh1_walk"
    return base / "kernels"


_LOADED: dict[str, object] = {}

# Argument types of the kernels as run_block calls them (the cache entries the workers write).
_SIG_KERNEL = "(float64[::1], float64[::1], int64)"
_SIG_CONTACT = "(float64[::1], float64[::1], int64, int64)"
_SIG_PUSH = "(float64[::1], float64[:, :, ::1], int64, int64)"
_SECONDS_PER_LINE = 0.0035  # compile time per generated line, one core of the 2-core machine of the docs

_WORKER = """
import importlib.util, sys
path, name, jobs = sys.argv[1], sys.argv[2], sys.argv[3:]
spec = importlib.util.spec_from_file_location(name, path)
mod = importlib.util.module_from_spec(spec)
sys.modules[name] = mod
spec.loader.exec_module(mod)
from numba.core.sigutils import normalize_signature
for job in jobs:
    fn, sig = job.split("=", 1)
    getattr(mod, fn).compile(tuple(normalize_signature(sig)[0]))  # types, as the cache index keys them
    print(fn, flush=True)
"""


def compile_jobs() -> int:
    """Worker processes that compile a new program's kernels: ``$RH1_WALK_COMPILE_JOBS``, else the
    CPU count (at most 4); 1 compiles them in this process alone, at the program's first call."""
    env = os.environ.get("RH1_WALK_COMPILE_JOBS")
    try:
        n = int(env) if env else min(os.cpu_count() or 1, 4)
    except ValueError:
        n = 1
    return max(1, n)


def _is_cached(disp) -> bool:
    """Whether numba's cache holds an index for the dispatcher (wherever NUMBA_CACHE_DIR puts it)."""
    try:
        return bool(disp._cache._cache_file._load_index())  # {} without an index for this source
    except Exception:  # a numba without these internals, an unreadable index: assume a first run
        return False


class _Compile:
    """The worker processes compiling a new program's kernels into numba's cache, and their progress
    line; :meth:`wait` joins them (the first call of the program waits there)."""

    def __init__(self, prog: LaneProgram, path: Path, name: str) -> None:
        import subprocess

        from .firstrun import progress

        jobs = [(k.name, _SIG_KERNEL, len(k.body) + len(k.pre) + len(k.guard)) for k in prog.kernels]
        if prog.others:
            jobs.append(("contact_scalar", _SIG_CONTACT, 80))
        jobs.append(("push_block", _SIG_PUSH, 30))
        n = min(compile_jobs(), len(jobs))
        shares: list[list[tuple[str, str, int]]] = [[] for _ in range(n)]
        load = [0] * n
        for job in sorted(jobs, key=lambda j: -j[2]):  # longest first, to the least loaded share
            i = load.index(min(load))
            shares[i].append(job)
            load[i] += job[2]
        # the workers share the cores with this process, which compiles the env's own kernels meanwhile
        eta = _SECONDS_PER_LINE * max(load) * (1.3 if n > 1 else 1.0) + 5.0
        self.bar = progress("the substep kernels for this model", len(jobs), eta)
        self.workers: list = []
        self.left: list[tuple[str, str, int]] = []  # compiled here at the first call: no worker took them
        if n == 1:  # one job: no workers, this process compiles them all at the first call
            self.left, shares = shares[0], []
        for share in shares:
            try:
                w = subprocess.Popen(
                    [sys.executable, "-c", _WORKER, str(path), name, *(f"{f}={s}" for f, s, _ in share)],
                    stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                )
            except OSError:
                self.left += share
                continue
            self.workers.append(w)
            self.bar.watch(w.stdout)

    def wait(self, mod) -> None:
        """Compile what no worker took here, wait for the workers, close the progress line."""
        try:
            from numba.core.sigutils import normalize_signature

            for fn, sig, _ in self.left:
                # argument types, not the string: numba's cache index is keyed by what compile() is given
                getattr(mod, fn).compile(tuple(normalize_signature(sig)[0]))
                self.bar.advance()
            for w in self.workers:
                w.wait()
        finally:
            self.kill()
            self.bar.close()

    def kill(self) -> None:
        for w in self.workers:
            if w.poll() is None:
                w.kill()
                w.wait()


_PENDING: dict[int, _Compile] = {}  # by id() of the program's module (kept in _LOADED for the process)


def _join(mod) -> None:
    """Wait for the workers compiling ``mod``'s kernels, if any are still pending."""
    c = _PENDING.pop(id(mod), None)
    if c is not None:
        c.wait(mod)


@atexit.register
def _stop_workers() -> None:
    """A process that ends before its program's first call takes its compile workers with it."""
    for c in _PENDING.values():
        c.kill()
        c.bar.abandon()


def load_program(prog: LaneProgram, wait: bool = True):
    """The compiled module of ``prog`` (written to the kernel cache by the hash of its source).

    On a first run (nothing in numba's cache for it) its kernels are compiled by
    :func:`compile_jobs` worker processes, with a progress line, and the first call links them
    from the cache. ``wait=False`` returns while they work (:func:`program_for` waits), so that
    this process can compile other things meanwhile (the simulator starts them at construction)."""
    src = prog.source()
    key = hashlib.sha1(src.encode()).hexdigest()[:16]
    mod = _LOADED.get(key)
    if mod is None:
        d = kernel_dir()
        try:
            d.mkdir(parents=True, exist_ok=True)
        except OSError:  # a read-only home: compile in the temporary directory instead
            d = Path(tempfile.gettempdir()) / "rh1_walk_kernels"
            d.mkdir(parents=True, exist_ok=True)
        path = d / f"lanes_{key}.py"
        if not path.exists() or path.read_text() != src:
            tmp = path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(src)
            os.replace(tmp, path)
        name = f"rh1_lanes_{key}"
        spec = importlib.util.spec_from_file_location(name, path)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[name] = mod
        spec.loader.exec_module(mod)
        if not _is_cached(mod.run_block):
            _PENDING[id(mod)] = _Compile(prog, path, name)
        _LOADED[key] = mod
    if wait:
        _join(mod)
    return mod


def compiling() -> bool:
    """Whether worker processes are still compiling a program that has not been called yet."""
    return bool(_PENDING)


_PROGRAMS: dict[bytes, tuple[object, int]] = {}


def program_for(model: Model, groups: np.ndarray, group_sphere: np.ndarray, cp_local: np.ndarray,
                cp_foot: np.ndarray, single: bool = False, wait: bool = True) -> tuple[object, int]:
    """(compiled module, n_slots) for a model and contact set, generated once per process.

    ``single``: the program for one robot (:class:`~dynamics.simulator.Simulator`): the same
    layout and operations, lane 0 only, without the lane loops, so that it compiles in far less
    time (no vector bodies and remainders); its numbers are those of any lane of a batch.
    ``wait=False``: on a first run, return while the workers compile (:func:`load_program`); a
    later call with ``wait=True`` (the default) waits for them."""
    h = hashlib.sha1(b"single" if single else b"lanes")
    for a in (model.topology, model.body_kin, model.gravity, groups, group_sphere, cp_local, cp_foot):
        h.update(np.ascontiguousarray(a).tobytes())
        h.update(str(np.shape(a)).encode())
    key = h.digest()
    hit = _PROGRAMS.get(key)
    if hit is None:
        prog = LaneProgram(model, groups, group_sphere, cp_local, cp_foot, single)
        hit = _PROGRAMS[key] = (load_program(prog, wait), prog.n_slots)
    elif wait:
        _join(hit[0])
    return hit


def pack_params(dt: float, max_speed: float, floor: np.ndarray, jparams: np.ndarray) -> np.ndarray:
    """P for the generated kernels: dt, max_speed, the packed floor (FP_*), jparams row by row (JP_*)."""
    if jparams.shape[1] != 8:
        raise ValueError("jparams must have 8 columns (JP_*)")
    return np.ascontiguousarray(np.concatenate([[dt, max_speed], floor, jparams.ravel()]), dtype=np.float64)
