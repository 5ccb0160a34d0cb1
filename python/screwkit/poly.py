"""Polynomial elimination and continuation tools (Roth's slides: resultants, dialytic elimination,
homotopy continuation), used as independent checks on the inverse kinematics and exposed as tools.

* ``sylvester_resultant(p, q)`` — eliminate y from P(x, y) = sum p[i, j] x^i y^j and Q(x, y):
  the coefficients of Res_y(P, Q)(x) in increasing powers of x, up to the degree bound
  n deg_x P + m deg_x Q (higher ones can come out as rounding-size values). Computed from the
  Sylvester determinant at points of the unit circle, interpolated by the inverse DFT.
* ``sylvester_matrix(a, b)`` — the Sylvester matrix of two univariate polynomials.
* ``trig_real_roots(a, b)`` — the real roots in [0, 2pi) of the trigonometric polynomial
  a[0] + sum_k a[k] cos k theta + b[k-1] sin k theta (degree n <= 16): isolated on a 128-point grid
  with a bound on the cubic Hermite interpolant's error, ambiguous intervals halved down to the
  coefficients' rounding level, each root Newton-polished. The general 6R solver uses it on
  det M(theta3).
* ``matrix_polynomial_eigen(M)`` — all finite x and v != 0 with (M[0] + x M[1] + ... + x^d M[d]) v = 0,
  by the companion linearization solved as a generalized (QZ) eigenproblem (a singular M[d] gives
  eigenvalues at infinity, counted, not returned).
* ``dialytic(equations, multipliers)`` — dialytic elimination: equations in (x, y_1 ... y_k) with x
  suppressed are multiplied by monomials of the y's until there are as many as power products;
  returns the values of x, the y's read from the null vectors, and the matrices M(x).
* ``solve_homotopy(system)`` — every isolated solution of a square polynomial system by a
  total-degree homotopy with the random-gamma trick, RK4 predictor / Newton corrector, tracked in
  projective space (so paths to infinity stay bounded) with a cycle-number test at the end.

Polynomials in several variables are given as (coefficients (T,), exponents (T, n)) pairs:
sum_t c[t] prod_i x_i^e[t, i].
"""

from typing import List, NamedTuple, Sequence, Tuple

import numpy as np

from ._core import poly as _poly

__all__ = ["sylvester_resultant", "sylvester_matrix", "trig_real_roots", "TrigRoots", "matrix_polynomial_eigen",
           "dialytic", "Dialytic", "solve_homotopy", "HomotopySolutions"]


def sylvester_resultant(p, q) -> np.ndarray:
    """Res_y(P, Q)(x) for P = sum p[i, j] x^i y^j (p: rows are powers of x, columns powers of y)."""
    return _poly.sylvester_resultant(p, q)


def sylvester_matrix(a, b) -> np.ndarray:
    """The (m + n) x (m + n) Sylvester matrix of a(y), b(y), coefficients in increasing powers."""
    return _poly.sylvester_matrix(np.asarray(a, dtype=complex), np.asarray(b, dtype=complex))


class TrigRoots(NamedTuple):
    """Real roots of a trigonometric polynomial, ascending in [0, 2pi)."""

    roots: np.ndarray        # (k,)
    double_root: np.ndarray  # (k,) bool: a (near-)double root, reported once
    unresolved: bool         # some roots lie in a cluster or flat stretch within rounding of zero


def trig_real_roots(a, b, imag_tol: float = 1e-6) -> TrigRoots:
    """Real roots in [0, 2pi) of a[0] + sum_{k=1..n} (a[k] cos k theta + b[k-1] sin k theta), 1 <= n <= 16.

    A local minimum of |p| that a complex pair theta +- i eta with eta <= imag_tol would produce counts
    as one (double) root, flagged. ``unresolved`` says that an interval stayed ambiguous down to the
    coefficients' rounding level (roots there are ill-determined by the coefficients).
    """
    roots, dbl, unresolved = _poly.trig_real_roots(a, b, imag_tol)
    return TrigRoots(roots, dbl, bool(unresolved))


def matrix_polynomial_eigen(M: Sequence, inf_tol: float = 1e-12) -> Tuple[np.ndarray, np.ndarray, int]:
    """(values (k,), vectors (n, k), number at infinity) of (sum_j x^j M[j]) v = 0."""
    return _poly.matrix_polynomial_eigen(list(M), inf_tol)


class Dialytic(NamedTuple):
    x: np.ndarray          # values of the suppressed variable (complex, finite eigenvalues)
    others: np.ndarray     # (k, n_other): the other variables, read from the null vectors
    monomials: np.ndarray  # (N, n_other) exponents of the power products (the columns of M)
    M: List[np.ndarray]    # M[j]: the coefficient matrix of x^j


def _as_terms(eq, nvars):
    c, e = eq
    c = np.asarray(c, dtype=float).ravel()
    e = np.asarray(e, dtype=int).reshape(len(c), nvars)
    return c, e


def dialytic(equations: Sequence, multipliers: Sequence[Sequence], inf_tol: float = 1e-12) -> Dialytic:
    """Dialytic elimination with the first variable x suppressed.

    equations: (coefficients (T,), exponents (T, 1 + k)) pairs in (x, y_1, ..., y_k);
    multipliers[i]: exponent vectors (k,) of the monomials in the y's that equation i is multiplied
    by (e.g. [[0], [1]] for f and y f). The products' power products in the y's become the linear
    unknowns; their number must equal the number of equations made. Each y_i is read from a null
    vector as the ratio of the entries of y_i * m and m for a power product m present in both
    (the constant 1 when it is one of them)."""
    if not equations:
        raise ValueError("dialytic: no equations")
    nv = np.asarray(equations[0][1]).reshape(len(np.ravel(equations[0][0])), -1).shape[1]
    if len(multipliers) != len(equations):
        raise ValueError(f"dialytic: {len(equations)} equations but {len(multipliers)} multiplier lists")
    rows = []  # (x power -> {y monomial: coefficient})
    for eq, mults in zip(equations, multipliers):
        c, e = _as_terms(eq, nv)
        for mono in mults:
            mono = np.asarray(mono, dtype=int).reshape(nv - 1)
            row = {}
            for ct, et in zip(c, e):
                key = (int(et[0]), tuple(int(v) for v in et[1:] + mono))
                row[key] = row.get(key, 0.0) + ct
            rows.append(row)
    monos = sorted({k[1] for row in rows for k in row}, key=lambda m: (-sum(m), tuple(-v for v in m)))
    if len(monos) != len(rows):
        raise ValueError(f"dialytic: {len(rows)} equations for {len(monos)} power products; the multipliers "
                         "must make the system square")
    col = {m: i for i, m in enumerate(monos)}
    d = max(k[0] for row in rows for k in row)
    M = [np.zeros((len(rows), len(monos))) for _ in range(d + 1)]
    for r, row in enumerate(rows):
        for (px, m), v in row.items():
            M[px][r, col[m]] += v
    x, V, _ = _poly.matrix_polynomial_eigen(M, inf_tol)
    others = np.full((len(x), nv - 1), np.nan, dtype=complex)
    for i in range(nv - 1):
        unit = tuple(1 if j == i else 0 for j in range(nv - 1))
        pairs = [(col[m], col[tuple(a + b for a, b in zip(m, unit))]) for m in monos
                 if tuple(a + b for a, b in zip(m, unit)) in col]
        if not pairs:
            continue
        for k in range(len(x)):  # the pair with the largest denominator is the best conditioned
            den, num = max(pairs, key=lambda p: abs(V[p[0], k]))
            others[k, i] = V[num, k] / V[den, k]
    return Dialytic(x, others, np.array(monos, dtype=int).reshape(len(monos), nv - 1), M)


class HomotopySolutions(NamedTuple):
    solutions: np.ndarray  # (k, n) complex: the distinct finite solutions
    real: np.ndarray       # (k,) bool: imaginary parts below 1e-8 (x 1 + |x|)
    endpoints: np.ndarray  # (paths, n) complex: every path's endpoint (NaN unless finite)
    ends: np.ndarray       # (paths,) 0 finite, 1 at infinity, 2 failed
    residuals: np.ndarray  # (paths,) scaled residual at finite endpoints
    steps: np.ndarray      # (paths,) predictor-corrector steps


def solve_homotopy(system: Sequence, seed: int = 1, tol: float = 1e-10, merge_tol: float = 1e-8,
                   infinity_tol: float = 1e-8, start: str = "total_degree") -> HomotopySolutions:
    """All isolated solutions of a square system [(coefficients, exponents), ...] (n equations in n
    variables) by homotopy continuation from a start system: "total_degree" (x_i^d_i - 1, prod d_i
    paths) or "product" (prod_j prod_m (x_j - r_ijm) with d_ij = the degree of equation i in x_j:
    as many paths as the permanent of d, far fewer for systems of low degree in each variable, e.g.
    3 equations of degree 2 in each of 3 variables: 48 paths instead of 216). Finite endpoints
    closer than merge_tol (relative) are one solution (a multiple root ends several paths). An
    endpoint with |x0| / |X| <= infinity_tol in the projective patch is at infinity: finite solutions
    larger than about 1 / infinity_tol (scale the variables) are reported there. Paths ending on
    singular solution sets may fail (ends == 2)."""
    sysl = [(np.asarray(c, dtype=complex).ravel(), np.asarray(e, dtype=float)) for c, e in system]
    X, ends, res, steps = _poly.solve_homotopy(sysl, seed, tol, infinity_tol, start)
    ends = np.asarray(ends, dtype=np.int8)
    sols = []
    for x in X[ends == 0]:
        if not any(np.linalg.norm(x - s) <= merge_tol * (1 + np.linalg.norm(s)) for s in sols):
            sols.append(x)
    S = np.array(sols, dtype=complex).reshape(len(sols), len(system))
    real = np.all(np.abs(S.imag) <= 1e-8 * (1 + np.abs(S)), axis=1)
    return HomotopySolutions(S, real, X, ends, np.asarray(res), np.asarray(steps))
