"""A primal-dual interior-point Newton method with the exact Lagrangian Hessian, for

    min f(x)  subject to  c(x) = 0,  lo <= x <= hi,

the problems DMOC poses (``dmoc.Problem.solve(solver="newton")``). It follows the structure of
Wächter & Biegler's IPOPT: a log barrier on the bounds (relaxed by 1e-8), primal-dual Newton steps
on the barrier problem's KKT conditions, the fraction-to-the-boundary rule, monotone barrier
updates and a filter line search; an inertia-free curvature test (Chiang & Zavala) decides the
regularisation in place of a factorisation's inertia, and a Gauss-Newton step on the constraint
violation stands in for IPOPT's restoration phase. The linear algebra is sparse (scipy's SuperLU
on the KKT matrix).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

_EPS = np.finfo(float).eps


@dataclass
class Result:
    x: np.ndarray
    lam: np.ndarray          # equality multipliers: grad f = J^T lam + z_lo - z_hi
    z_lo: np.ndarray
    z_hi: np.ndarray
    iterations: int
    success: bool
    status: str
    primal: float            # max |c(x)|
    dual: float              # max |grad f - J^T lam - z_lo + z_hi| / max(1, |grad f|)
    complementarity: float
    bounds: float            # the largest violation of the original bounds (at most the 1e-8 relaxation)


def solve(evaluate, hessian, x0, lo, hi, tol=1e-8, max_iterations=3000, verbose=False) -> Result:
    """``evaluate(x, jacobian) -> (f, grad f, c, J)`` (J scipy.sparse (m, n)) or, with
    jacobian=False, ``(f, c)``; ``hessian(x, lam) -> W``, the Hessian of f - lam^T c (scipy.sparse
    (n, n)). lo, hi: bounds (+-inf: none). evaluate and hessian raise ValueError outside the
    problem's domain: at x0 that propagates, elsewhere the step is shortened or the solve stops."""
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):   # log(0) = -inf: a rejected trial
        return _solve(evaluate, hessian, np.asarray(x0, float).copy(), np.asarray(lo, float),
                      np.asarray(hi, float), tol, max_iterations, verbose)


def _solve(evaluate, hessian, x, lo_orig, hi_orig, tol, max_iterations, verbose) -> Result:
    n = x.size
    has_lo, has_hi = np.isfinite(lo_orig), np.isfinite(hi_orig)
    lo = np.where(has_lo, lo_orig - 1e-8 * np.maximum(1.0, np.abs(lo_orig)), -np.inf)
    hi = np.where(has_hi, hi_orig + 1e-8 * np.maximum(1.0, np.abs(hi_orig)), np.inf)
    # the smallest slack kept (representable next to the bound), and x0 pushed into the interior
    s_min = 1e-14 * np.maximum(1.0, np.maximum(np.where(has_lo, np.abs(lo), 0.0), np.where(has_hi, np.abs(hi), 0.0)))
    width = np.where(has_lo & has_hi, hi - lo, np.inf)
    x[has_lo] = np.maximum(x[has_lo], (lo + np.minimum(1e-2 * np.maximum(1.0, np.abs(lo)), 1e-2 * width))[has_lo])
    x[has_hi] = np.minimum(x[has_hi], (hi - np.minimum(1e-2 * np.maximum(1.0, np.abs(hi)), 1e-2 * width))[has_hi])

    def slacks(x):
        return np.where(has_lo, x - lo, 1.0), np.where(has_hi, hi - x, 1.0)

    def barrier(f, x, mu):
        return f - mu * (np.log(x[has_lo] - lo[has_lo]).sum() + np.log(hi[has_hi] - x[has_hi]).sum())

    mu = 0.1
    s_lo, s_hi = slacks(x)
    z_lo, z_hi = np.where(has_lo, mu / s_lo, 0.0), np.where(has_hi, mu / s_hi, 0.0)
    f, g, c, J = evaluate(x, True)
    m = c.size

    def multipliers(J, g, z_lo, z_hi):
        """Least-squares lam (J J^T lam = J (g - z_lo + z_hi)); 0 if that is singular or > 1e3."""
        if not m:
            return np.zeros(0)
        JJ = (J @ J.T + 1e-12 * max(1.0, abs(J).max()) ** 2 * sp.eye(m)).tocsc()
        try:
            lam = splu(JJ).solve(J @ (g - z_lo + z_hi))
        except RuntimeError:
            return np.zeros(m)
        return lam if np.all(np.isfinite(lam)) and np.abs(lam).max(initial=0.0) <= 1e3 else np.zeros(m)

    lam = multipliers(J, g, z_lo, z_hi)

    def errors(mu):
        s_lo, s_hi = slacks(x)
        dual = np.abs(g - J.T @ lam - z_lo + z_hi).max(initial=0.0)
        comp = max(np.abs(np.where(has_lo, s_lo * z_lo - mu, 0.0)).max(initial=0.0),
                   np.abs(np.where(has_hi, s_hi * z_hi - mu, 0.0)).max(initial=0.0))
        s_d = max(100.0, (np.abs(lam).sum() + np.abs(z_lo).sum() + np.abs(z_hi).sum()) / max(1, m + n)) / 100.0
        return max(dual / s_d, np.abs(c).max(initial=0.0), comp / s_d), dual, comp

    def result(it, status, success=False):
        _, dual, comp = errors(0.0)
        bounds = float(np.maximum(0.0, np.maximum(lo_orig - x, x - hi_orig)).max(initial=0.0))
        return Result(x, lam, z_lo, z_hi, it, success, status, float(np.abs(c).max(initial=0.0)),
                      float(dual / max(1.0, np.abs(g).max(initial=0.0))), float(comp), bounds)

    theta_max = 10.0 * max(1.0, np.abs(c).sum())   # tighter than IPOPT's 1e4: no full restoration phase
    filt = []   # (theta, phi) pairs the iterates may not return to (reset with each barrier update)
    delta_prev = 0.0
    for it in range(max_iterations + 1):
        e0, dual, _ = errors(0.0)
        if verbose:
            print(f"{it:4d} f {f: .10e} |c| {np.abs(c).max(initial=0):.2e} dual {dual:.2e} mu {mu:.1e}")
        if e0 <= tol:
            return result(it, "optimal", True)
        if it == max_iterations:
            return result(it, "maximum iterations reached")
        while errors(mu)[0] <= 10.0 * mu and mu > tol / 10:
            mu = max(tol / 10, min(0.2 * mu, mu**1.5))
            filt = []
        s_lo, s_hi = slacks(x)
        sigma = np.where(has_lo, z_lo / s_lo, 0.0) + np.where(has_hi, z_hi / s_hi, 0.0)
        grad_phi = g - np.where(has_lo, mu / s_lo, 0.0) + np.where(has_hi, mu / s_hi, 0.0)
        r = grad_phi - J.T @ lam
        try:
            W = sp.csc_matrix(hessian(x, lam))
        except ValueError:
            return result(it, "the Hessian cannot be evaluated at the iterate")
        # Newton step on the barrier KKT system (sparse LU), regularised until the curvature test
        # passes; a near-singular J (exploding multipliers) gets the (2,2) block -delta_c I
        delta, delta_c = 0.0, 1e-12
        while True:
            K = sp.bmat([[W + sp.diags(sigma + delta), J.T], [J, -delta_c * sp.eye(m)]], format="csc")
            try:
                sol = splu(K).solve(-np.r_[r, c])
            except RuntimeError:   # exactly singular
                sol = None
            if sol is not None and np.all(np.isfinite(sol)):
                dx, dlam = sol[:n], -sol[n:]
                if delta_c < 1e-9 and np.abs(dlam).max(initial=0.0) > 1e8 * max(1.0, np.abs(lam).max(initial=0.0)):
                    delta_c = 1e-8 * mu**0.25
                    continue
                curvature = dx @ (W @ dx) + dx @ ((sigma + delta) * dx)
                if curvature >= 1e-10 * (dx @ dx) or np.abs(dx).max(initial=0.0) < 1e-14:
                    break
            elif delta_c < 1e-9:
                delta_c = 1e-8 * mu**0.25
                continue
            delta = max(1e-4, 0.33 * delta_prev) if delta == 0.0 else 8.0 * delta
            if delta > 1e20:
                return result(it, "the Newton system cannot be regularised")
        if delta:
            delta_prev = delta
        dz_lo = np.where(has_lo, mu / s_lo - z_lo - (z_lo / s_lo) * dx, 0.0)
        dz_hi = np.where(has_hi, mu / s_hi - z_hi + (z_hi / s_hi) * dx, 0.0)
        tau = max(0.99, 1.0 - mu)

        def max_step(v, dv):
            neg = dv < 0
            return min(1.0, float(np.min(-tau * v[neg] / dv[neg]))) if np.any(neg) else 1.0

        alpha = min(max_step(s_lo[has_lo], dx[has_lo]), max_step(s_hi[has_hi], -dx[has_hi]))
        alpha_z = min(max_step(z_lo[has_lo], dz_lo[has_lo]), max_step(z_hi[has_hi], dz_hi[has_hi]))
        theta, phi = np.abs(c).sum(), barrier(f, x, mu)
        slope = grad_phi @ dx
        tiny = np.abs(dx).max(initial=0.0) <= 10 * _EPS * (1.0 + np.abs(x).max(initial=0.0))
        accepted = False
        # filter line search (IPOPT's): where the step is a descent direction for the barrier
        # objective phi that dominates the violation theta, require Armijo decrease of phi;
        # elsewhere a step that reduces theta or phi against the current point and the filter.
        # A step at rounding level is taken as it is (IPOPT's tiny-step rule).
        for _ in range(40):
            xt = x + alpha * dx
            try:
                ft, ct = evaluate(xt, False)
                theta_t, phi_t = np.abs(ct).sum(), barrier(ft, xt, mu)
                ok = np.isfinite(phi_t) and np.isfinite(theta_t)
            except ValueError:
                ok = False
            if ok:
                if tiny:
                    accepted = True
                    break
                in_filter = any(theta_t >= (1 - 1e-5) * th and phi_t >= ph - 1e-5 * th for th, ph in filt)
                armijo = slope < 0 and alpha * (-slope) ** 2.3 > theta**1.1 and theta <= 1e-4 * theta_max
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
        if not accepted:
            if np.abs(c).max(initial=0.0) <= tol:
                return result(it, "no acceptable step from a feasible point")
            # restoration: Gauss-Newton steps on the violation alone, then fresh multipliers and filter
            try:
                dx = -(J.T @ splu((J @ J.T + 1e-12 * sp.eye(m)).tocsc()).solve(c))
            except RuntimeError:
                return result(it, "restoration failed (singular Jacobian)")
            alpha = min(max_step(s_lo[has_lo], dx[has_lo]), max_step(s_hi[has_hi], -dx[has_hi]))
            for _ in range(30):
                xt = x + alpha * dx
                try:
                    ft, ct = evaluate(xt, False)
                    accepted = np.isfinite(ft) and np.all(np.isfinite(ct)) and np.abs(ct).sum() < (1 - 1e-5) * theta
                except ValueError:
                    accepted = False
                if accepted:
                    break
                alpha *= 0.5
            if not accepted:
                return result(it, "line search and restoration failed")
            dlam, dz_lo, dz_hi, alpha_z = None, np.zeros(n), np.zeros(n), 0.0
            filt = []
        # keep slacks representable (s z = mu with a tiny mu can ask for less than a rounding)
        xt = np.clip(xt, lo + s_min, hi - s_min)
        try:
            f, g, c, J = evaluate(xt, True)
        except ValueError:
            return result(it, "the derivatives cannot be evaluated at the accepted point")
        x = xt
        lam = multipliers(J, g, z_lo, z_hi) if dlam is None else lam + alpha * dlam
        z_lo = z_lo + alpha_z * dz_lo
        z_hi = z_hi + alpha_z * dz_hi
        # keep the bound multipliers within a factor 1e10 of mu / s (IPOPT's kappa_Sigma)
        s_lo, s_hi = slacks(x)
        z_lo = np.where(has_lo, np.clip(z_lo, mu / (1e10 * s_lo), 1e10 * mu / s_lo), 0.0)
        z_hi = np.where(has_hi, np.clip(z_hi, mu / (1e10 * s_hi), 1e10 * mu / s_hi), 0.0)
    return result(max_iterations, "maximum iterations reached")
