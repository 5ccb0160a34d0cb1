"""A primal-dual interior-point Newton method with the exact Lagrangian Hessian, for

    min f(x)  subject to  c(x) = 0,  lo <= x <= hi,

the problems DMOC poses (``dmoc.Problem.solve(solver="newton")``). It follows the structure of
Wächter & Biegler's IPOPT (log barrier on the bounds, primal-dual Newton steps on the barrier
problem's KKT conditions, fraction-to-the-boundary rule, monotone barrier updates) with a
backtracking line search that accepts a step decreasing either the constraint violation or the
barrier objective, and an inertia-free curvature test (Chiang & Zavala) in place of a factorisation's
inertia. The linear algebra is sparse (scipy's SuperLU on the KKT matrix).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu


@dataclass
class Result:
    x: np.ndarray
    lam: np.ndarray          # equality multipliers, grad f = J^T lam + z_lo - z_hi
    z_lo: np.ndarray
    z_hi: np.ndarray
    iterations: int
    success: bool
    status: str
    primal: float            # max |c|
    dual: float              # max |grad f - J^T lam - z_lo + z_hi| / max(1, |grad f|)
    complementarity: float


def solve(evaluate, hessian, x0, lo, hi, tol=1e-8, max_iterations=200, verbose=False) -> Result:
    """See _solve; a trial point's log of a zero slack is +inf barrier (rejected), not a warning."""
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        return _solve(evaluate, hessian, x0, lo, hi, tol, max_iterations, verbose)


def _solve(evaluate, hessian, x0, lo, hi, tol, max_iterations, verbose) -> Result:
    """``evaluate(x) -> (f, grad f, c, J)`` (J a scipy.sparse or dense (m, n)); ``hessian(x, lam)
    -> W``, the Hessian of f - lam^T c (n, n, scipy.sparse). lo, hi: bounds (+-inf: none). Raises
    ValueError where evaluate does at x0."""
    x = np.asarray(x0, float).copy()
    n = x.size
    lo_orig, hi_orig = np.asarray(lo, float), np.asarray(hi, float)
    has_lo, has_hi = np.isfinite(lo_orig), np.isfinite(hi_orig)
    # relax the bounds by 1e-8 (IPOPT's bound_relax_factor) so that a slack never rounds to 0; the
    # result is put back inside the original bounds
    with np.errstate(invalid="ignore"):
        lo = np.where(has_lo, lo_orig - 1e-8 * np.maximum(1.0, np.abs(lo_orig)), -np.inf)
        hi = np.where(has_hi, hi_orig + 1e-8 * np.maximum(1.0, np.abs(hi_orig)), np.inf)
    # push x0 into the interior (IPOPT's bound_push 1e-2, bound_frac 1e-2)
    with np.errstate(invalid="ignore"):
        width = np.where(has_lo & has_hi, hi - lo, np.inf)
    s_min = 1e-14 * np.maximum(1.0, np.maximum(np.where(has_lo, np.abs(lo), 0.0), np.where(has_hi, np.abs(hi), 0.0)))
    push_lo = np.minimum(1e-2 * np.maximum(1.0, np.abs(lo)), 1e-2 * width)
    push_hi = np.minimum(1e-2 * np.maximum(1.0, np.abs(hi)), 1e-2 * width)
    x[has_lo] = np.maximum(x[has_lo], (lo + push_lo)[has_lo])
    x[has_hi] = np.minimum(x[has_hi], (hi - push_hi)[has_hi])
    mu = 0.1
    s_lo = np.where(has_lo, x - lo, 1.0)
    s_hi = np.where(has_hi, hi - x, 1.0)
    z_lo = np.where(has_lo, mu / s_lo, 0.0)
    z_hi = np.where(has_hi, mu / s_hi, 0.0)
    f, g, c, J = evaluate(x)
    m = c.size
    lam = np.zeros(m)
    if m:   # least-squares multipliers: J J^T lam = J (g - z_lo + z_hi)
        Js = sp.csc_matrix(J)
        JJ = (Js @ Js.T + 1e-12 * max(1.0, abs(Js).max()) ** 2 * sp.eye(m)).tocsc()
        try:
            lam = splu(JJ).solve(Js @ (g - z_lo + z_hi))
        except RuntimeError:
            pass
    theta0 = np.abs(c).sum()
    filt = []   # (theta, phi) pairs the iterates may not return to (reset with each barrier update)
    delta_prev = 0.0

    def barrier(f, x):
        return f - mu * (np.log(x[has_lo] - lo[has_lo]).sum() + np.log(hi[has_hi] - x[has_hi]).sum())

    def errors(g, c, lam, z_lo, z_hi, mu):
        s_lo = np.where(has_lo, x - lo, 0.0)
        s_hi = np.where(has_hi, hi - x, 0.0)
        dual = np.abs(g - J.T @ lam - z_lo + z_hi).max(initial=0.0)   # J: the current Jacobian
        comp = max(np.abs(s_lo * z_lo - np.where(has_lo, mu, 0.0)).max(initial=0.0),
                   np.abs(s_hi * z_hi - np.where(has_hi, mu, 0.0)).max(initial=0.0))
        s_d = max(100.0, (np.abs(lam).sum() + np.abs(z_lo).sum() + np.abs(z_hi).sum()) / max(1, m + n)) / 100.0
        return max(dual / s_d, np.abs(c).max(initial=0.0), comp / s_d), dual, comp

    status, it = "maximum iterations reached", 0
    for it in range(max_iterations + 1):
        e0, dual, comp = errors(g, c, lam, z_lo, z_hi, 0.0)
        if verbose:
            print(f"{it:4d} f {f: .10e} |c| {np.abs(c).max(initial=0):.2e} dual {dual:.2e} mu {mu:.1e}, "
                  f"min slack {min(np.min(x[has_lo] - lo[has_lo], initial=np.inf), np.min(hi[has_hi] - x[has_hi], initial=np.inf)):.1e}")
        if e0 <= tol:
            status = "optimal"
            break
        if it == max_iterations:
            break
        while errors(g, c, lam, z_lo, z_hi, mu)[0] <= 10.0 * mu and mu > tol / 10:
            mu = max(tol / 10, min(0.2 * mu, mu**1.5))
            filt = []
        s_lo = np.where(has_lo, x - lo, 1.0)
        s_hi = np.where(has_hi, hi - x, 1.0)
        sigma = np.where(has_lo, z_lo / s_lo, 0.0) + np.where(has_hi, z_hi / s_hi, 0.0)
        r = g - J.T @ lam - np.where(has_lo, mu / s_lo, 0.0) + np.where(has_hi, mu / s_hi, 0.0)
        W = sp.csc_matrix(hessian(x, lam))
        Js = sp.csc_matrix(J)
        # Newton step on the barrier KKT system (sparse LU), regularised until the curvature test passes
        delta = 0.0
        while True:
            K = sp.bmat([[W + sp.diags(sigma + delta), Js.T], [Js, -1e-12 * sp.eye(m)]], format="csc")
            try:
                sol = splu(K).solve(-np.r_[r, c])
            except RuntimeError:   # exactly singular
                sol = None
            if sol is not None and np.all(np.isfinite(sol)):
                dx = sol[:n]
                curvature = dx @ (W @ dx) + dx @ ((sigma + delta) * dx)
                if curvature >= 1e-10 * (dx @ dx) or np.abs(dx).max(initial=0.0) < 1e-14:
                    break
            delta = max(1e-4, 0.33 * delta_prev) if delta == 0.0 else 8.0 * delta
            if delta > 1e20:
                return Result(x, lam, z_lo, z_hi, it, False, "the Newton system cannot be regularised",
                              np.abs(c).max(initial=0.0), dual, comp)
        if delta:
            delta_prev = delta
        dlam = -sol[n:]
        dz_lo = np.where(has_lo, mu / s_lo - z_lo - (z_lo / s_lo) * dx, 0.0)
        dz_hi = np.where(has_hi, mu / s_hi - z_hi + (z_hi / s_hi) * dx, 0.0)
        tau = max(0.99, 1.0 - mu)

        def max_step(v, dv):
            neg = dv < 0
            return min(1.0, float(np.min(-tau * v[neg] / dv[neg]))) if np.any(neg) else 1.0

        alpha = min(max_step(s_lo[has_lo], dx[has_lo]), max_step(s_hi[has_hi], -dx[has_hi]))
        alpha_z = min(max_step(z_lo[has_lo], dz_lo[has_lo]), max_step(z_hi[has_hi], dz_hi[has_hi]))
        # filter line search (IPOPT's): where the step is a descent direction for the barrier
        # objective phi that dominates the violation theta, require Armijo decrease of phi; elsewhere
        # accept a step that reduces theta or phi against the current point and every filter entry
        theta, phi = np.abs(c).sum(), barrier(f, x)
        slope = (g + np.where(has_lo, -mu / s_lo, 0.0) + np.where(has_hi, mu / s_hi, 0.0)) @ dx
        theta_max = 10.0 * max(1.0, theta0)   # tighter than IPOPT's 1e4: no restoration phase here
        accepted = False
        for _ in range(40):
            xt = x + alpha * dx
            try:
                ft, gt, ct, Jt = evaluate(xt)
                ok = np.isfinite(ft) and np.all(np.isfinite(ct))
            except ValueError:
                ok = False
            if ok:
                theta_t, phi_t = np.abs(ct).sum(), barrier(ft, xt)
                if not np.isfinite(phi_t):
                    alpha *= 0.5
                    continue
                in_filter = any(theta_t >= (1 - 1e-5) * th and phi_t >= ph - 1e-5 * th for th, ph in filt)
                switching = slope < 0 and alpha * (-slope) ** 2.3 > theta ** 1.1
                armijo = switching and theta <= 1e-4 * max(1.0, theta0)
                if armijo:
                    accepted = phi_t <= phi + 1e-4 * alpha * slope and not in_filter
                else:
                    accepted = (theta_t <= theta_max and not in_filter
                                and (theta_t <= (1 - 1e-5) * theta or phi_t <= phi - 1e-5 * theta))
                if accepted:
                    if not armijo:
                        filt.append((theta, phi))
                    break
            alpha *= 0.5
        if not accepted:   # restoration: Gauss-Newton steps on the violation alone, then a fresh filter
            Js = sp.csc_matrix(J)
            try:
                dx = -(Js.T @ splu((Js @ Js.T + 1e-12 * sp.eye(m)).tocsc()).solve(c))
            except RuntimeError:
                dx = np.zeros(n)
            alpha = min(max_step(s_lo[has_lo], dx[has_lo]), max_step(s_hi[has_hi], -dx[has_hi]))
            for _ in range(30):
                xt = x + alpha * dx
                try:
                    ft, gt, ct, Jt = evaluate(xt)
                    accepted = np.isfinite(ft) and np.all(np.isfinite(ct)) and np.abs(ct).sum() < (1 - 1e-5) * theta
                except ValueError:
                    accepted = False
                if accepted:
                    break
                alpha *= 0.5
            if not accepted:
                return Result(x, lam, z_lo, z_hi, it, False, "line search and restoration failed",
                              np.abs(c).max(initial=0.0), dual, comp)
            dlam, dz_lo, dz_hi, alpha_z = np.zeros(m), np.zeros(n), np.zeros(n), 0.0
            filt = []
        if np.any(xt[has_lo] - lo[has_lo] < s_min[has_lo]) or np.any(hi[has_hi] - xt[has_hi] < s_min[has_hi]):
            # slacks at rounding level (s z = mu with a tiny mu): keep them representable
            xt = np.clip(xt, lo + s_min, hi - s_min)
            ft, gt, ct, Jt = evaluate(xt)
        x, f, g, c, J = xt, ft, gt, ct, Jt
        lam = lam + alpha * dlam
        z_lo = z_lo + alpha_z * dz_lo
        z_hi = z_hi + alpha_z * dz_hi
        # keep the bound multipliers within a factor 1e10 of the barrier's mu / s (IPOPT's kappa_Sigma)
        s_lo = np.where(has_lo, x - lo, 1.0)
        s_hi = np.where(has_hi, hi - x, 1.0)
        z_lo = np.where(has_lo, np.clip(z_lo, mu / (1e10 * s_lo), 1e10 * mu / s_lo), 0.0)
        z_hi = np.where(has_hi, np.clip(z_hi, mu / (1e10 * s_hi), 1e10 * mu / s_hi), 0.0)
    e0, dual, comp = errors(g, c, lam, z_lo, z_hi, 0.0)
    x = np.clip(x, lo_orig, hi_orig)
    return Result(x, lam, z_lo, z_hi, it, status == "optimal", status, float(np.abs(c).max(initial=0.0)),
                  float(dual / max(1.0, np.abs(g).max(initial=0.0))), float(comp))
