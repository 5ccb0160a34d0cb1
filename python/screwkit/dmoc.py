"""Discrete mechanics and optimal control, DMOC (Ober-Blöbaum, Junge & Marsden, section 2).

Problem 2.5: minimise the discrete control effort over the configurations q_0 .. q_N and the
control samples u_k of a forced variational integrator (midpoint or trapezoid), subject to

* q_0 = q0 and q_N = qT (NaN entries of qT leave those coordinates free),
* the initial momentum condition (2.8)  D2 L(q_0, qd0) + D1 L_d(q_0, q_1) + f_0^- = 0,
* the forced discrete Euler-Lagrange equations (2.10d)  D2 L_d(q_{k-1}, q_k) + D1 L_d(q_k, q_{k+1})
  + f_{k-1}^+ + f_k^- = 0,
* the final momentum condition (2.9)  -D2 L(q_N, qdT) + D2 L_d(q_{N-1}, q_N) + f_{N-1}^+ = 0 (at q_N,
  which is qT where qT is fixed, so that free coordinates of qT are allowed),
* bounds on q, on u and on the step velocities (q_{k+1} - q_k) / h,

with cost sum_k h sum_l b_l sum_j R_j u_{k,l,j}^2 (the scheme's quadrature of int u^T R u dt,
second order like L_d); optionally a free final time T = N h (h a variable) with a cost
time_weight * T. The equations, their values and their analytic Jacobians (dense n x n blocks on a
three-step band) are evaluated in C++ (``screwkit._core.dmoc.Transcription``), a few steps per call; IPOPT or SNOPT (inside Drake) solves the NLP through ``MathematicalProgram`` with
the band's sparsity pattern. Both use a limited-memory quasi-Newton Hessian (Drake's setting).

    prob = dmoc.Problem(system, N, T, q0, qd0, qT, qdT, force=..., bounds={"u": (-50, 50)})
    sol = prob.solve(solver="ipopt")
    sol.q, sol.p, sol.qd   # (N + 1, n) at sol.t
    sol.u                  # (N, samples, m) at sol.u_times (N, samples)
    sol.cost, sol.status, sol.success, sol.iterations, sol.kkt
    q, qd = sol.state(t); u = sol.control(t)   # continuous reconstructions

``system`` is a ``variational.Lagrangian`` or a ``Chain`` (its ``ChainLagrangian`` with gravity
``gravity``; the default force is then ``JointTorques(n, chain.damping)``).
"""

from __future__ import annotations

import math
import os
import re
import tempfile
import time
from dataclasses import dataclass, field
from typing import Dict, Optional

import numpy as np

from . import dynamics as _dynamics
from . import variational as _variational
from ._core import Chain
from ._core import dmoc as _d

Transcription = _d.Transcription
Block = _d.Block

__all__ = ["Problem", "Solution", "Transcription", "Block", "orbit_transfer", "orbit_replay_miss", "two_link",
           "two_link_chain",
           "puma560_chain", "puma560_point_to_point", "PUMA560_ARMATURE", "PUMA560_TORQUE_LIMITS", "TWO_LINK_GRAVITY"]

# Columns (variables) per constraint block: each call into Drake costs a fixed ~20 us plus ~1 us per
# AutoDiff scalar in and out, and the dense AutoDiff gradients grow with the square of a block.
_BLOCK_COLUMNS = 160


def _pair(bound, size, name):
    try:
        lo, hi = bound
    except (TypeError, ValueError):
        raise ValueError(f"bounds[{name!r}] must be a (lower, upper) pair") from None
    lo = np.broadcast_to(np.asarray(lo, dtype=float), (size,)).copy()
    hi = np.broadcast_to(np.asarray(hi, dtype=float), (size,)).copy()
    if np.isnan(lo).any() or np.isnan(hi).any() or np.any(lo > hi):
        raise ValueError(f"bounds[{name!r}] must be lower <= upper, no NaN (use +-inf for none)")
    return lo, hi


def _vector(x, n, name, allow_nan=False):
    x = np.asarray(x, dtype=float)
    if x.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got {x.shape}")
    if not (np.all(np.isfinite(x[~np.isnan(x)])) if allow_nan else np.all(np.isfinite(x))):
        raise ValueError(f"{name} must be finite" + (" (NaN: free)" if allow_nan else ""))
    return x


@dataclass
class Solution:
    """The optimal discrete trajectory and what the solver reported."""

    t: np.ndarray          # (N + 1,) knot times
    q: np.ndarray          # (N + 1, n)
    p: np.ndarray          # (N + 1, n) discrete momenta: p_k = p^-_k (k < N), p_N = p^+_{N-1}
    qd: np.ndarray         # (N + 1, n) velocities with D2 L(q_k, qd_k) = p_k
    u: np.ndarray          # (N, samples, m) control samples
    u_times: np.ndarray    # (N, samples) their times
    cost: float            # the discrete objective: effort (+ time_weight * T when the time is free)
    success: bool
    status: str            # the solver's own status
    solver: str
    iterations: Optional[int]   # major iterations from the solver's log (None if it has none)
    evaluations: int            # constraint-Jacobian evaluations
    # KKT residuals: "primal" max |c_e| (2.8, 2.10d, 2.9), "bounds" the largest bound violation,
    # "dual" the stationarity of the Lagrangian with the solver's multipliers, relative to |grad f|
    kkt: Dict[str, float] = field(default_factory=dict)
    solve_time: float = 0.0     # wall time of the solve, s

    def control(self, t):
        """u(t), (m,) or (len(t), m): linear through the samples (held at the ends); replays the
        discrete forces to the scheme's order 2."""
        times, values = _control_samples(self.u_times, self.u)
        t = np.asarray(t, dtype=float)
        out = np.stack([np.interp(t.ravel(), times, values[:, j]) for j in range(values.shape[1])], axis=-1)
        return out.reshape(t.shape + (values.shape[1],))

    def state(self, t):
        """(q(t), qd(t)): the cubic Hermite interpolant of (q_k, qd_k) at the knots."""
        t = np.asarray(t, dtype=float)
        ts = self.t
        h = ts[1] - ts[0]
        k = np.clip(np.floor((t.ravel() - ts[0]) / h).astype(int), 0, len(ts) - 2)
        s = ((t.ravel() - ts[k]) / h)[:, None]
        q0, q1, v0, v1 = self.q[k], self.q[k + 1], self.qd[k] * h, self.qd[k + 1] * h
        h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
        q = h00 * q0 + h10 * v0 + h01 * q1 + h11 * v1
        qd = ((6 * s**2 - 6 * s) * q0 + (3 * s**2 - 4 * s + 1) * v0 + (6 * s - 6 * s**2) * q1 + (3 * s**2 - 2 * s) * v1) / h
        n = self.q.shape[1]
        return q.reshape(t.shape + (n,)), qd.reshape(t.shape + (n,))

    def controller(self):
        """A ``control.OpenLoopController`` replaying :meth:`control` (for ``control.simulate`` or
        ``screwkit.drake.simulate``; the force must be joint torques)."""
        from .control import OpenLoopController

        times, values = _control_samples(self.u_times, self.u)
        if times[0] > self.t[0]:
            times, values = np.r_[self.t[0], times], np.vstack([values[:1], values])
        if times[-1] < self.t[-1]:
            times, values = np.r_[times, self.t[-1]], np.vstack([values, values[-1:]])
        return OpenLoopController(times, values)


def _control_samples(u_times, u):
    """Strictly increasing sample times and values: samples that share a time (the trapezoid's step
    ends) are averaged."""
    times, values = u_times.ravel(), u.reshape(-1, u.shape[-1])
    keys, inverse = np.unique(np.round(times / max(times.max(), 1.0), 12), return_inverse=True)
    counts = np.bincount(inverse)
    avg = np.zeros((len(keys), values.shape[1]))
    np.add.at(avg, inverse, values)
    t_avg = np.bincount(inverse, weights=times) / counts
    return t_avg, avg / counts[:, None]


class Problem:
    """Problem 2.5 with fixed final time T = N h (see the module docstring)."""

    def __init__(self, system, N: int, T: float, q0, qd0, qT, qdT, *, force=None, bounds=None,
                 method: str = "midpoint", effort=None, gravity=(0.0, 0.0, -9.81), free_time: bool = False,
                 T_bounds=None, time_weight: float = 0.0):
        if isinstance(system, Chain):
            chain = system
            system = _variational.ChainLagrangian(_dynamics.Dynamics(chain, gravity=gravity))
            if force is None:
                force = _variational.JointTorques(chain.dof, chain.damping)
        if not isinstance(system, _variational.Lagrangian):
            raise ValueError("system must be a variational.Lagrangian or a Chain")
        n = system.dof
        if force is None:
            force = _variational.JointTorques(n)
        if not isinstance(N, (int, np.integer)) or N < 1:
            raise ValueError(f"N must be an integer >= 1, got {N!r}")
        if not (np.isfinite(T) and T > 0):
            raise ValueError(f"T must be finite and > 0, got {T!r}")
        if method not in ("midpoint", "trapezoid"):
            raise ValueError(f"method must be 'midpoint' or 'trapezoid' (explicit L_d), got {method!r}")
        self.system, self.force, self.N, self.T, self.method = system, force, int(N), float(T), method
        self.h = self.T / self.N
        self.q0 = _vector(q0, n, "q0")
        self.qd0 = _vector(qd0, n, "qd0")
        self.qT = _vector(qT, n, "qT", allow_nan=True)
        self.qdT = _vector(qdT, n, "qdT")
        self.integrator = _variational.VariationalIntegrator(system, self.h, method, force)
        self.free_time = bool(free_time)
        self.transcription = _d.Transcription(self.integrator, self.N, self.qd0, self.qdT, self.free_time)
        if not (np.isfinite(time_weight) and time_weight >= 0):
            raise ValueError(f"time_weight must be finite and >= 0, got {time_weight!r}")
        self.time_weight = float(time_weight)
        if not self.free_time and (T_bounds is not None or time_weight):
            raise ValueError("T_bounds and time_weight need free_time=True")
        self.T_bounds = (0.1 * self.T, 10.0 * self.T) if T_bounds is None else tuple(map(float, T_bounds))
        if not (len(self.T_bounds) == 2 and 0 < self.T_bounds[0] <= self.T <= self.T_bounds[1] < np.inf):
            raise ValueError(f"T_bounds must be 0 < lower <= T <= upper < inf, got {T_bounds!r}")
        self.samples, self.m = self.integrator.samples, force.controls
        self.effort = None if effort is None else _vector(effort, self.m, "effort")
        self.weights = self.transcription.effort_weights(self.effort)
        self.unit_weights = self.weights / self.h   # per unit step: the effort is h * sum(unit_weights * u^2)
        bounds = {} if bounds is None else dict(bounds)
        unknown = set(bounds) - {"q", "u", "v"}
        if unknown:
            raise ValueError(f"unknown bounds {sorted(unknown)}: use 'q', 'u' and 'v' (step velocities)")
        inf = np.inf
        self.q_bounds = _pair(bounds.get("q", (-inf, inf)), n, "q")
        self.u_bounds = _pair(bounds.get("u", (-inf, inf)), self.m, "u")
        self.v_bounds = _pair(bounds["v"], n, "v") if "v" in bounds else None
        if self.v_bounds is not None and self.free_time:
            raise ValueError("velocity bounds are not supported with a free final time")
        lo, hi = self.q_bounds
        if np.any((self.q0 < lo) | (self.q0 > hi)) or np.any((self.qT < lo) | (self.qT > hi)):  # NaN compares False
            raise ValueError("q0 or qT violates the q bounds")
        unknowns = (self.N - 1) * n + int(np.isnan(self.qT).sum()) + self.N * self.samples * self.m + self.free_time
        if unknowns < self.transcription.num_equations:
            raise ValueError(f"N = {self.N} leaves {unknowns} free variables for {self.transcription.num_equations} "
                             "equations: take more steps")

    @property
    def dof(self) -> int:
        return self.system.dof

    def _blocks(self):
        tr = self.transcription
        n, sm = tr.dof, tr.step_controls
        per = max(1, _BLOCK_COLUMNS // (n + sm))   # steps per block: ~ (B + 2) n + (B + 1) sm columns
        return [tr.block(e, min(e + per, self.N + 1)) for e in range(0, self.N + 1, per)]

    def _block_x(self, b, q, u, h):
        """A block's variables [q[q_begin:q_end], u[u_begin:u_end] (, h)], flat."""
        x = np.r_[q[b.q_begin:b.q_end].ravel(), u[b.u_begin:b.u_end].ravel()]
        return np.r_[x, h] if self.free_time else x

    def q_scaling(self) -> np.ndarray:
        """The scale s of each coordinate in the solver's variables q = s * y: s_i proportional to
        1 / (L_vv)_ii at (q0, qd0) (geometric mean 1). Then u ~ (L_vv)_ii s_i y'' has one scale in
        every joint, and the quasi-Newton Hessian is not spread by the inertia ratios (1e5 between a
        PUMA's base and its last wrist joint)."""
        a = np.abs(np.diag(self.system.hessians(self.q0, self.qd0)[2]))
        if not np.all((a > 0) & np.isfinite(a)):
            return np.ones(self.dof)
        return np.exp(np.mean(np.log(a))) / a

    def initial_guess(self):
        """(q, u): q on the quintic from (q0, qd0) to (qT, qdT) with zero boundary accelerations
        (free coordinates of qT: where the mean boundary velocity takes them), and the u that
        minimise the equations' residual along it in least squares (the quintic is no trajectory,
        so some residual stays): a start close to the dynamics."""
        n, N, T = self.dof, self.N, self.T
        qT = np.where(np.isnan(self.qT), self.q0 + 0.5 * T * (self.qd0 + self.qdT), self.qT)
        s = np.linspace(0.0, 1.0, N + 1)[:, None]   # quintic Hermite, zero boundary accelerations
        h00, h10 = 1 - 10 * s**3 + 15 * s**4 - 6 * s**5, s - 6 * s**3 + 8 * s**4 - 3 * s**5
        h01, h11 = 10 * s**3 - 15 * s**4 + 6 * s**5, -4 * s**3 + 7 * s**4 - 3 * s**5
        q = h00 * self.q0 + h10 * T * self.qd0 + h01 * qT + h11 * T * self.qdT
        q = np.clip(q, *self.q_bounds)
        u = np.zeros((N, self.samples, self.m))
        tr, sm = self.transcription, self.transcription.step_controls
        if not sm:
            return q, u
        # equation e sees u_{e-1} and u_e: the normal equations of min |c + Ju du| are block
        # tridiagonal (N blocks of sm x sm), solved by block elimination in O(N sm^3)
        c = np.empty((N + 1, n))
        Bm, Bp = np.zeros((N + 1, n, sm)), np.zeros((N + 1, n, sm))   # dc_e/du_{e-1}, dc_e/du_e
        try:
            for b in self._blocks():
                ce, J = tr.evaluate(b, self._block_x(b, q, u, self.h), True)
                base = (b.q_end - b.q_begin) * n
                for e in range(b.e_begin, b.e_end):
                    r = slice((e - b.e_begin) * n, (e - b.e_begin + 1) * n)
                    c[e] = ce[r]
                    if e >= 1:
                        j = base + (e - 1 - b.u_begin) * sm
                        Bm[e] = J[r, j:j + sm]
                    if e < N:
                        j = base + (e - b.u_begin) * sm
                        Bp[e] = J[r, j:j + sm]
        except ValueError:   # the guess leaves the system's domain
            return q, u
        D = np.einsum("eij,eik->ejk", Bp[:N], Bp[:N]) + np.einsum("eij,eik->ejk", Bm[1:], Bm[1:])
        off = np.einsum("eij,eik->ejk", Bm[1:N], Bp[1:N])                  # A_{k, k+1}, k = 0 .. N-2
        rhs = -(np.einsum("eij,ei->ej", Bp[:N], c[:N]) + np.einsum("eij,ei->ej", Bm[1:], c[1:]))
        D += 1e-12 * max(1.0, float(np.abs(D).max())) * np.eye(sm)          # rounding-level regularisation
        for k in range(1, N):
            W = np.linalg.solve(D[k - 1], off[k - 1]).T                      # A_{k-1,k}^T D_{k-1}^-1
            D[k] -= W @ off[k - 1]
            rhs[k] -= W @ rhs[k - 1]
        x = np.empty((N, sm))
        x[N - 1] = np.linalg.solve(D[N - 1], rhs[N - 1])
        for k in range(N - 2, -1, -1):
            x[k] = np.linalg.solve(D[k], rhs[k] - off[k] @ x[k + 1])
        return q, np.clip(x.reshape(N, self.samples, self.m), *self.u_bounds)

    def _guess(self, initial_guess):
        """The checked initial guess (q (N+1, n), u (N, samples, m)), default initial_guess()."""
        N, n = self.N, self.dof
        q_init, u_init = self.initial_guess() if initial_guess is None else initial_guess
        q_init, u_init = np.asarray(q_init, float), np.asarray(u_init, float)
        if u_init.shape == (N, self.samples * self.m) and self.samples == 1:
            u_init = u_init.reshape(N, 1, self.m)
        if q_init.shape != (N + 1, n) or u_init.shape != (N, self.samples, self.m):
            raise ValueError(f"initial_guess must be (q ({N + 1}, {n}), u ({N}, {self.samples}, {self.m})), "
                             f"got {q_init.shape} and {u_init.shape}")
        if not (np.all(np.isfinite(q_init)) and np.all(np.isfinite(u_init))):
            raise ValueError("initial_guess must be finite")
        return q_init, u_init

    def _solution(self, q, u, h, success, status, solver, iterations, evaluations, kkt, elapsed) -> Solution:
        """The Solution of an optimum (q, u, h): momenta, velocities, times, cost."""
        N, n, sm = self.N, self.dof, self.transcription.step_controls
        vi = self.integrator if not self.free_time else _variational.VariationalIntegrator(
            self.system, h, self.method, self.force)
        p, qd = np.full((N + 1, n), np.nan), np.full((N + 1, n), np.nan)
        try:   # a failed solve may end outside the system's domain: NaN there
            for k in range(N):
                p[k], pp = vi.legendre(q[k], q[k + 1], u[k] if sm else None)
            p[N] = pp
            qd = np.array([self.system.velocity(q[k], p[k]) for k in range(N + 1)])
        except ValueError:
            pass
        t = np.linspace(0.0, N * h, N + 1)
        u_times = t[:-1, None] + h * vi.nodes[None, :]
        wh = self.unit_weights
        cost = h * float(wh @ u.ravel() ** 2) + (self.time_weight * N * h if self.free_time else 0.0)
        return Solution(t=t, q=q, p=p, qd=qd, u=u, u_times=u_times, cost=cost, success=success, status=status,
                        solver=solver, iterations=iterations, evaluations=evaluations, kkt=kkt, solve_time=elapsed)

    def _solve_newton(self, initial_guess, tol, max_iterations, verbose) -> Solution:
        """Problem 2.5 by the interior-point Newton method (screwkit._interior_point) with the
        exact Hessian: the effort's, and that of lam^T c from Transcription.lagrangian_hessian."""
        import scipy.sparse as sp

        from . import _interior_point

        if self.v_bounds is not None:
            raise ValueError("solver='newton' takes bounds on q, u and T only (no velocity bounds)")
        tr, N, n, sm = self.transcription, self.N, self.dof, self.transcription.step_controls
        nq, nv, ft = (N + 1) * n, tr.num_variables, self.free_time
        q_init, u_init = self._guess(initial_guess)
        z0 = np.r_[q_init.ravel(), u_init.ravel(), [self.h] if ft else []]
        lo, hi = np.full(nv, -np.inf), np.full(nv, np.inf)
        lo[:nq], hi[:nq] = np.tile(self.q_bounds[0], N + 1), np.tile(self.q_bounds[1], N + 1)
        lo[nq:nq + N * sm], hi[nq:nq + N * sm] = (np.tile(b, N * self.samples) for b in self.u_bounds)
        if ft:
            lo[-1], hi[-1] = self.T_bounds[0] / N, self.T_bounds[1] / N
        fixed = np.zeros(nv, bool)
        fixed[:n] = True
        fixed[N * n:nq] = ~np.isnan(self.qT)
        z0[:n], z0[N * n:nq] = self.q0, np.where(np.isnan(self.qT), z0[N * n:nq], self.qT)
        free = ~fixed
        block = tr.block(0, N + 1)
        wh = self.unit_weights
        iu = slice(nq, nq + N * sm)
        # the rows and columns of each step's Hessian block in z: q_k, q_{k+1}, u_k (, h)
        steps = np.arange(N)[:, None]
        idx = np.hstack([steps * n + np.arange(2 * n), nq + steps * sm + np.arange(sm),
                         np.full((N, 1), nv - 1) if ft else np.zeros((N, 0), int)])
        # the sparse Jacobian from the blocks: each block's pattern, mapped to global rows and columns
        column = np.cumsum(free) - 1                       # z index -> free-variable index
        pattern = []
        for b in self._blocks():
            nz = tr.sparsity(b)
            qc = (b.q_end - b.q_begin) * n
            local = nz[:, 1]
            glob = np.where(local < qc, b.q_begin * n + local, nq + b.u_begin * sm + local - qc)
            if ft:
                glob = np.where(local == tr.shape(b)[1] - 1, nv - 1, glob)
            keep = free[glob]
            pattern.append((b, nz[keep, 0], nz[keep, 1], b.e_begin * n + nz[keep, 0], column[glob[keep]]))
        counter = [0]

        def full(x):
            z = z0.copy()
            z[free] = x
            return z

        def evaluate(x, jacobian):
            z = full(x)
            h = z[-1] if ft else self.h
            f = h * float(wh @ z[iu] ** 2) + (self.time_weight * N * h if ft else 0.0)
            if not jacobian:
                return f, tr.evaluate(block, z)
            counter[0] += 1
            c = np.empty(tr.num_equations)
            rows, cols, vals = [], [], []
            for b, lr, lc, gr, gc in pattern:
                cb, Jb = tr.evaluate(b, self._block_x(b, z[:nq].reshape(N + 1, n), z[iu].reshape(N, sm), h), True)
                c[b.e_begin * n:b.e_end * n] = cb
                rows.append(gr), cols.append(gc), vals.append(Jb[lr, lc])
            J = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                              shape=(tr.num_equations, int(free.sum())))
            g = np.zeros(nv)
            g[iu] = 2.0 * h * wh * z[iu]
            if ft:
                g[-1] = wh @ z[iu] ** 2 + self.time_weight * N
            return f, g[free], c, J

        d = tr.step_variables
        rows, cols = np.broadcast_to(idx[:, :, None], (N, d, d)).ravel(), np.broadcast_to(idx[:, None, :], (N, d, d)).ravel()
        iuu = np.arange(nq, nq + N * sm)

        def hessian(x, lam):
            z = full(x)
            h = z[-1] if ft else self.h
            blocks = tr.lagrangian_hessian(z[:nq].reshape(N + 1, n), z[iu].reshape(N, sm), h if ft else 0.0,
                                           lam.reshape(N + 1, n))
            r, c, v = [rows, iuu], [cols, iuu], [-blocks.ravel(), 2.0 * h * wh]
            if ft:
                r += [iuu, np.full(N * sm, nv - 1)]
                c += [np.full(N * sm, nv - 1), iuu]
                v += [2.0 * wh * z[iu]] * 2
            W = sp.coo_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))), shape=(nv, nv)).tocsc()
            return W[free][:, free]

        start = time.perf_counter()
        res = _interior_point.solve(evaluate, hessian, z0[free], lo[free], hi[free], tol=tol,
                                    max_iterations=max_iterations, verbose=verbose)
        elapsed = time.perf_counter() - start
        z = full(res.x)
        h = z[-1] if ft else self.h
        q, u = z[:nq].reshape(N + 1, n), z[iu].reshape(N, self.samples, self.m)
        kkt = {"primal": res.primal, "bounds": res.bounds, "dual": res.dual}
        return self._solution(q, u, h, res.success, res.status, "newton", res.iterations, counter[0], kkt, elapsed)

    def residuals(self, q, u, h=None) -> np.ndarray:
        """The equations c_e (2.8, 2.10d, 2.9) at (q, u) (and the step h, default T / N), ((N + 1), n)."""
        tr = self.transcription
        b = tr.block(0, self.N + 1)
        x = np.r_[np.asarray(q, float).ravel(), np.asarray(u, float).ravel()]
        if self.free_time:
            x = np.r_[x, self.h if h is None else h]
        elif h is not None and h != self.h:
            raise ValueError("h is fixed at T / N: make the Problem with free_time=True")
        return tr.evaluate(b, x).reshape(self.N + 1, self.dof)

    def solve(self, solver: str = "ipopt", initial_guess=None, *, tol: float = 1e-8, max_iterations: int = 3000,
              options: Optional[dict] = None, verbose: bool = False) -> Solution:
        """Solve with ``"ipopt"`` or ``"snopt"`` (through Drake: quasi-Newton), or ``"newton"``
        (screwkit's interior-point Newton method with the exact Lagrangian Hessian, dense linear
        algebra; no velocity bounds); ``initial_guess`` (q (N+1, n), u (N, samples, m)) defaults to
        :meth:`initial_guess`; ``tol`` is the solver's optimality tolerance; ``options`` adds
        Drake solver options by name."""
        if solver == "newton":
            if options:
                raise ValueError("options are for the Drake solvers ('ipopt', 'snopt')")
            return self._solve_newton(initial_guess, tol, max_iterations, verbose)
        from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff
        from pydrake.solvers import IpoptSolver, MathematicalProgram, SnoptSolver, SolverOptions

        if solver not in ("ipopt", "snopt"):
            raise ValueError(f"solver must be 'ipopt', 'snopt' or 'newton', got {solver!r}")
        tr, N, n, sm = self.transcription, self.N, self.dof, self.transcription.step_controls
        prog = MathematicalProgram()
        sq = self.q_scaling()
        Q = prog.NewContinuousVariables(N + 1, n, "y")   # the solver's variables: q = sq * y
        U = prog.NewContinuousVariables(N, sm, "u") if sm else np.zeros((N, 0), dtype=object)
        H = prog.NewContinuousVariables(1, "h") if self.free_time else np.zeros(0, dtype=object)
        qlo, qhi = (np.tile(b, (N + 1, 1)) for b in self.q_bounds)
        qlo[0] = qhi[0] = self.q0
        fixed = ~np.isnan(self.qT)
        qlo[N, fixed] = qhi[N, fixed] = self.qT[fixed]
        nq = (N + 1) * n   # simple constraints and the columns (in z = [q, u]) of their variables:
        simple = [(prog.AddBoundingBoxConstraint((qlo / sq).ravel(), (qhi / sq).ravel(), Q.ravel()), np.arange(nq))]
        if sm:
            ulo, uhi = (np.tile(b, N * self.samples) for b in self.u_bounds)
            if np.isfinite(ulo).any() or np.isfinite(uhi).any():
                simple.append((prog.AddBoundingBoxConstraint(ulo, uhi, U.ravel()), nq + np.arange(N * sm)))
            w = self.weights.reshape(N, sm)
            if not self.free_time:
                for k in range(N):   # one small cost per step: Drake differentiates a cost densely in its variables
                    prog.AddQuadraticCost(np.diag(2.0 * w[k]), np.zeros(sm), U[k], is_convex=True)
            else:   # h sum_i (w_i / h0) u_i^2: bilinear in h and u^2
                wh = self.unit_weights

                def effort(x):
                    if x.dtype != object:
                        return x[-1] * (wh @ x[:-1] ** 2)
                    v = ExtractValue(x).ravel()
                    g = np.r_[2.0 * v[-1] * wh * v[:-1], wh @ v[:-1] ** 2] @ ExtractGradient(x)
                    return InitializeAutoDiff(np.array([v[-1] * (wh @ v[:-1] ** 2)]), g[None, :])[0, 0]

                prog.AddCost(effort, np.r_[U.ravel(), H])
        if self.free_time:
            simple.append((prog.AddBoundingBoxConstraint(self.T_bounds[0] / N, self.T_bounds[1] / N, H),
                           np.array([tr.num_variables - 1])))
            if self.time_weight:
                prog.AddLinearCost(np.array([self.time_weight * N]), 0.0, H)
        if self.v_bounds is not None:
            A = np.hstack([-np.diag(sq), np.diag(sq)]) / self.h
            for k in range(N):
                simple.append((prog.AddLinearConstraint(A, self.v_bounds[0], self.v_bounds[1], np.r_[Q[k], Q[k + 1]]),
                               np.arange(k * n, (k + 2) * n)))
        counter = [0]
        bindings = []
        for b in self._blocks():
            rows, cols = tr.shape(b)
            eye = np.eye(cols)
            d = np.r_[np.tile(sq, b.q_end - b.q_begin), np.ones((b.u_end - b.u_begin) * sm + self.free_time)]

            def equations(x, b=b, eye=eye, rows=rows, d=d):
                # a trial point outside the system's domain (e.g. r <= 0) evaluates to NaN: the
                # solvers then shorten the step
                if x.dtype != object:
                    try:
                        return tr.evaluate(b, d * x)
                    except ValueError:
                        return np.full(rows, np.nan)
                counter[0] += 1
                try:
                    c, J = tr.evaluate(b, d * ExtractValue(x).ravel(), True)
                    J *= d
                except ValueError:
                    c, J = np.full(rows, np.nan), np.full((rows, len(eye)), np.nan)
                dx = ExtractGradient(x)
                if not (dx.shape == eye.shape and np.array_equal(dx, eye)):
                    J = J @ dx
                return InitializeAutoDiff(c, J).ravel()

            variables = np.concatenate([Q[b.q_begin:b.q_end].ravel(), U[b.u_begin:b.u_end].ravel(), H])
            binding = prog.AddConstraint(equations, np.zeros(rows), np.zeros(rows), variables,
                                         f"dmoc equations {b.e_begin}..{b.e_end - 1}")
            binding.evaluator().SetGradientSparsityPattern([tuple(map(int, rc)) for rc in tr.sparsity(b)])
            bindings.append((b, binding))
        q_init, u_init = self._guess(initial_guess)
        prog.SetInitialGuess(Q, q_init / sq)
        if sm:
            prog.SetInitialGuess(U, u_init.reshape(N, sm))
        if self.free_time:
            prog.SetInitialGuess(H, [self.h])

        opts = SolverOptions()
        with tempfile.TemporaryDirectory(prefix="screwkit-dmoc-") as tmp:
            log = os.path.join(tmp, "ipopt.log")
            if solver == "ipopt":
                s = IpoptSolver()
                for k, v in (("tol", tol), ("max_iter", int(max_iterations)), ("print_level", 5 if verbose else 0),
                             ("output_file", log), ("file_print_level", 3),
                             # quasi-Newton (Drake's IPOPT takes no user Hessian): a longer L-BFGS memory
                             # with the scalar2 start halves the iterations on DMOC problems
                             ("limited_memory_max_history", 20), ("limited_memory_initialization", "scalar2"),
                             # SPRAL (the wheel's linear solver) with small supernodes: 25-30% faster here
                             ("spral_nemin", 8)):
                    opts.SetOption(s.solver_id(), k, v)
            else:
                s = SnoptSolver()
                for k, v in (("Major optimality tolerance", tol), ("Major feasibility tolerance", tol),
                             ("Major iterations limit", int(max_iterations)),
                             ("Iterations limit", 100 * int(max_iterations))):
                    opts.SetOption(s.solver_id(), k, v)
            for k, v in (options or {}).items():
                opts.SetOption(s.solver_id(), k, v)
            if not s.available():
                raise RuntimeError(f"{solver} is not available in this Drake build")
            start = time.perf_counter()
            result = s.Solve(prog, None, opts)
            elapsed = time.perf_counter() - start
            text = open(log, errors="replace").read() if os.path.exists(log) else ""

        q = sq * np.asarray(result.GetSolution(Q), float).reshape(N + 1, n)
        u = (np.asarray(result.GetSolution(U), float) if sm else np.zeros((N, 0))).reshape(N, self.samples, self.m)
        if solver == "ipopt":   # SNOPT's print file stays empty in Drake's build: no iteration count
            status = result.get_solver_details().ConvertStatusToString()
            found = re.findall(r"Number of Iterations\.*:\s*(\d+)", text)
            iterations = int(found[-1]) if found else None
        else:
            status = f"SNOPT info {result.get_solver_details().info}"
            iterations = None
        h = float(result.GetSolution(H)[0]) if self.free_time else self.h
        wh = self.unit_weights

        def kkt_report():
            # KKT residuals from the solver's multipliers (Drake's sign: grad f = sum of lambda^T grad g
            # over the equations, the bounds and the linear constraints), in the solver's variables y
            dy = np.r_[np.tile(sq, N + 1), np.ones(N * sm + self.free_time)]   # dx/dy
            grad = np.zeros(tr.num_variables)
            grad[nq:nq + N * sm] = 2.0 * h * wh * u.ravel()
            if self.free_time:
                grad[-1] = wh @ u.ravel() ** 2 + self.time_weight * N
            r = dy * grad
            primal = 0.0
            for b, binding in bindings:
                c, J = tr.evaluate(b, self._block_x(b, q, u, h), True)
                primal = max(primal, float(np.abs(c).max()))
                cols = np.r_[np.arange(b.q_begin * n, b.q_end * n), nq + np.arange(b.u_begin * sm, b.u_end * sm)]
                if self.free_time:
                    cols = np.r_[cols, tr.num_variables - 1]
                np.add.at(r, cols, -dy[cols] * (J.T @ np.asarray(result.GetDualSolution(binding), float)))
            for binding, cols in simple:
                A = binding.evaluator().GetDenseA()
                np.add.at(r, cols, -(A.T @ np.asarray(result.GetDualSolution(binding), float)))
            # a fixed variable's bound multiplier is free: no stationarity condition there
            free = np.r_[(qlo != qhi).ravel(), np.ones(N * sm + self.free_time, bool)]
            scale = max(1.0, float(np.abs(dy * grad).max(initial=0.0)))
            z = np.r_[q.ravel(), u.ravel()]
            lo = np.r_[qlo.ravel(), np.tile(self.u_bounds[0], N * self.samples)]
            hi = np.r_[qhi.ravel(), np.tile(self.u_bounds[1], N * self.samples)]
            if self.v_bounds is not None:
                v = (np.diff(q, axis=0) / h).ravel()
                vlo, vhi = (np.tile(b, N) for b in self.v_bounds)
                z, lo, hi = np.r_[z, v], np.r_[lo, vlo], np.r_[hi, vhi]
            if self.free_time:
                z, lo, hi = np.r_[z, N * h], np.r_[lo, self.T_bounds[0]], np.r_[hi, self.T_bounds[1]]
            kkt = {"primal": primal,                                     # max |c_e| of 2.8, 2.10d, 2.9
                   "bounds": float(np.maximum(0.0, np.maximum(lo - z, z - hi)).max(initial=0.0)),
                   "dual": float(np.abs(r[free]).max(initial=0.0)) / scale}   # relative stationarity
            return kkt

        try:   # a failed solve may end outside the system's domain: report NaN, keep the status
            kkt = kkt_report()
        except ValueError:
            kkt = {"primal": np.nan, "bounds": np.nan, "dual": np.nan}
        return self._solution(q, u, h, bool(result.is_success()), status, solver, iterations, counter[0], kkt, elapsed)


# --- the standard problems (the tests, examples and benchmarks solve these) -------------------

#: Reflected motor inertias J_m G^2 of the PUMA 560 (kg m^2; Armstrong, Khatib & Burdick's motor
#: inertias and gear ratios as in Corke's ``mdl_puma560``): they dominate its wrist's link inertias.
PUMA560_ARMATURE = (0.784, 2.325, 0.577, 0.191, 0.171, 0.194)
#: Torque bounds of the point-to-point example, N m.
PUMA560_TORQUE_LIMITS = (60.0, 40.0, 15.0, 4.0, 4.0, 4.0)


def orbit_transfer(N: int = 100, method: str = "midpoint", r0: float = 1.0, rT: float = 2.0, gm: float = 1.0) -> Problem:
    """Low-thrust transfer of a unit mass between the circular orbits r0 and rT (polar coordinates
    q = (r, phi), L = 1/2 (r'^2 + r^2 phi'^2) + gm / r, tangential thrust f = (0, r u)) in the time
    of the Hohmann ellipse, T = sqrt(4 pi^2 (r0 + rT)^3 / (8 gm)); the final angle is free."""
    T = math.sqrt(4 * math.pi**2 * (r0 + rT) ** 3 / (8 * gm))
    return Problem(_variational.KeplerPolar(1.0, gm), N, T, [r0, 0.0], [0.0, math.sqrt(gm / r0**3)],
                   [rT, np.nan], [0.0, math.sqrt(gm / rT**3)], force=_variational.PolarThrust(), method=method,
                   bounds={"q": ([0.1 * min(r0, rT), -np.inf], [np.inf, np.inf])})


def orbit_replay_miss(sol: Solution, r0: float = 1.0, rT: float = 2.0, gm: float = 1.0) -> float:
    """How far a replay of an orbit_transfer solution misses the target orbit: scipy's DOP853 (rtol
    = atol = 1e-12, steps <= h) integrates the continuous equations r'' = r phi'^2 - gm / r^2,
    (r^2 phi')' = r u under ``sol.control(t)`` from the initial circular orbit; returns
    max(|r - rT|, |r'|, |phi' - sqrt(gm / rT^3)|) at T."""
    from scipy.integrate import solve_ivp

    def rhs(t, x):
        r, _, rd, phd = x
        return [rd, phd, r * phd**2 - gm / r**2, sol.control(t)[0] / r - 2 * rd * phd / r]

    res = solve_ivp(rhs, (0.0, sol.t[-1]), [r0, 0.0, 0.0, math.sqrt(gm / r0**3)], method="DOP853", rtol=1e-12,
                    atol=1e-12, max_step=sol.t[1])
    r, _, rd, phd = res.y[:, -1]
    return max(abs(r - rT), abs(rd), abs(phd - math.sqrt(gm / rT**3)))


def two_link_chain(mass: float = 1.0, length: float = 1.0, radius: float = 0.01) -> Chain:
    """A planar arm of two uniform rods (revolute joints about z; at q = 0 it lies along x)."""
    axial, transverse = 0.5 * mass * radius**2, mass * (3 * radius**2 + length**2) / 12
    inertia = np.diag([axial, transverse, transverse])
    return Chain.from_dh([length, length], [0.0, 0.0], [0.0, 0.0], masses=[mass, mass],
                         coms=[[-length / 2, 0, 0]] * 2, inertias=[inertia, inertia])


#: Gravity of the two-link problem: along +x, so that the arm hangs down at q = 0.
TWO_LINK_GRAVITY = (9.81, 0.0, 0.0)


def two_link(N: int = 100, method: str = "midpoint", qT=(0.5, -0.5), T: float = 1.0) -> Problem:
    """Rest-to-rest swing of the hanging two-link arm from q = 0 to qT in T, minimising int u^T u."""
    return Problem(two_link_chain(), N, T, np.zeros(2), np.zeros(2), qT, np.zeros(2), method=method,
                   gravity=TWO_LINK_GRAVITY)


def puma560_chain() -> Chain:
    """The catalogue PUMA 560 with its reflected motor inertias (PUMA560_ARMATURE)."""
    from . import robots

    return robots.get("puma560").with_joint_dynamics(armature=PUMA560_ARMATURE)


def puma560_point_to_point(N: int = 100, method: str = "midpoint", qT=(0.8, -0.6, 0.5, 0.4, -0.5, 0.6),
                           T: float = 1.5) -> Problem:
    """Rest-to-rest move of the PUMA 560 (puma560_chain, gravity -z) from q = 0 to qT in T with the
    torque bounds PUMA560_TORQUE_LIMITS and its joint limits, minimising int u^T u."""
    chain = puma560_chain()
    limit = np.asarray(PUMA560_TORQUE_LIMITS)
    return Problem(chain, N, T, np.zeros(6), np.zeros(6), qT, np.zeros(6), method=method,
                   bounds={"u": (-limit, limit), "q": (chain.lower, chain.upper)})
