"""screwkit.poly: resultants, matrix-polynomial eigenvalues, dialytic elimination and homotopy
continuation, each checked against an independent computation or a known answer."""

import numpy as np
import pytest

from screwkit import poly

# Roth's slides, elimination example: f1 = 3 x1^2 x2^2 + 2 x2 + 9, f2 = 6 x1 x2 + x2 + 8; the slides
# give the resultant 516 x1^2 + 12 x1 - 7 and the real solution x1 = -0.129, x2 = -35.1.
F1 = ([3.0, 2.0, 9.0], [[2, 2], [0, 1], [0, 0]])
F2 = ([6.0, 1.0, 8.0], [[1, 1], [0, 1], [0, 0]])


def _bivariate(terms):
    c, e = terms
    e = np.asarray(e)
    P = np.zeros((e[:, 0].max() + 1, e[:, 1].max() + 1))
    for ct, (i, j) in zip(c, e):
        P[i, j] += ct
    return P


def _eval_terms(terms, x):
    c, e = terms
    return sum(ct * np.prod(np.power(x, et)) for ct, et in zip(c, np.asarray(e)))


def test_slides_resultant():
    r = poly.sylvester_resultant(_bivariate(F1), _bivariate(F2))
    assert r.shape == (5,)  # degree bound 1 * 2 + 2 * 1
    np.testing.assert_allclose(r[:3], [-7.0, 12.0, 516.0], rtol=1e-13)
    assert np.abs(r[3:]).max() <= 1e-12 * 516


def _sylvester_det_numpy(P, Q, x):
    """Independent: the Sylvester matrix of P(x, .) and Q(x, .) built here, its determinant."""
    a = np.polynomial.polynomial.polyval(x, P)  # coefficients in y at x (increasing powers)
    b = np.polynomial.polynomial.polyval(x, Q)
    m, n = len(a) - 1, len(b) - 1
    S = np.zeros((m + n, m + n), dtype=complex)
    for r in range(n):
        S[r, r:r + m + 1] = a[::-1]
    for r in range(m):
        S[n + r, r:r + n + 1] = b[::-1]
    return np.linalg.det(S)


def test_resultant_matches_sylvester_determinant():
    rng = np.random.default_rng(1)
    for _ in range(30):
        P = rng.normal(size=(rng.integers(1, 4), rng.integers(2, 5)))
        Q = rng.normal(size=(rng.integers(1, 4), rng.integers(2, 5)))
        r = poly.sylvester_resultant(P, Q)
        for x in rng.normal(size=4):
            want = _sylvester_det_numpy(P, Q, x)
            assert abs(np.polynomial.polynomial.polyval(x, r) - want) <= 1e-10 * (1 + abs(want))
        # the matrix of the binding is the same matrix (up to nothing: same convention)
        a = np.polynomial.polynomial.polyval(0.3, P)
        b = np.polynomial.polynomial.polyval(0.3, Q)
        assert abs(np.linalg.det(poly.sylvester_matrix(a, b)) - _sylvester_det_numpy(P, Q, 0.3)) <= 1e-10


def test_resultant_vanishes_at_common_roots():
    """P = (y - g(x)) A(x, y), Q = (y - g(x)) B(x, y) share y = g(x) for every x: Res = 0; and
    polynomials sharing only the point (x0, y0) have Res(x0) = 0."""
    rng = np.random.default_rng(2)
    x0, y0 = 0.7, -1.3
    for _ in range(20):
        # P(x, y) = (y - y0) a(x, y) + (x - x0) b(x, y), same for Q: both vanish at (x0, y0)
        A, B, C, D = (rng.normal(size=(2, 2)) for _ in range(4))
        def combine(U, V):
            out = np.zeros((3, 3))
            out[:2, 1:] += U
            out[:2, :2] -= y0 * U
            out[1:, :2] += V
            out[:2, :2] -= x0 * V
            return out
        P, Q = combine(A, B), combine(C, D)
        r = poly.sylvester_resultant(P, Q)
        scale = np.abs(r).max()
        assert abs(np.polynomial.polynomial.polyval(x0, r)) <= 1e-11 * scale


def test_matrix_polynomial_eigen_random_and_scalar():
    rng = np.random.default_rng(3)
    for n, d in ((1, 4), (3, 2), (5, 3), (12, 2)):
        M = [rng.normal(size=(n, n)) for _ in range(d + 1)]
        x, V, inf = poly.matrix_polynomial_eigen(M)
        assert inf == 0 and len(x) == n * d and V.shape == (n, n * d)
        for k in range(len(x)):
            Mx = sum(x[k] ** j * M[j] for j in range(d + 1))
            scale = sum(abs(x[k]) ** j * np.linalg.norm(M[j], 2) for j in range(d + 1))
            assert np.linalg.norm(Mx @ V[:, k]) <= 1e-10 * scale
            assert abs(np.linalg.norm(V[:, k]) - 1) <= 1e-12
        if n == 1:  # against numpy's polynomial roots
            want = np.sort_complex(np.polynomial.polynomial.polyroots([m[0, 0] for m in M]))
            np.testing.assert_allclose(np.sort_complex(x), want, rtol=1e-9)


def test_matrix_polynomial_eigen_singular_leading_coefficient():
    """M(x) = M0 + x M1 with M1 of rank 1 (n = 3): two eigenvalues at infinity, one finite."""
    rng = np.random.default_rng(4)
    M0 = rng.normal(size=(3, 3))
    u, v = rng.normal(size=3), rng.normal(size=3)
    M1 = np.outer(u, v)
    x, V, inf = poly.matrix_polynomial_eigen([M0, M1])
    assert inf == 2 and len(x) == 1
    assert abs(np.linalg.det(M0 + x[0] * M1)) <= 1e-10 * np.linalg.norm(M0) ** 3


def test_slides_dialytic_elimination():
    """Suppress x1; unknowns x2^2, x2, 1; equations f1, f2, x2 f2 (the slides' manufactured one)."""
    d = poly.dialytic([F1, F2], [[[0]], [[0], [1]]])
    assert d.monomials.tolist() == [[2], [1], [0]]
    assert len(d.M) == 3 and all(m.shape == (3, 3) for m in d.M)
    want = np.sort(np.roots([516.0, 12.0, -7.0]))
    got = np.sort(d.x.real)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    assert np.abs(d.x.imag).max() <= 1e-12
    for x1, (x2,) in zip(d.x, d.others):
        assert abs(_eval_terms(F1, [x1, x2])) <= 1e-9 * 300 and abs(_eval_terms(F2, [x1, x2])) <= 1e-9 * 300
    i = np.argmin(d.x.real)
    assert round(d.x[i].real, 3) == -0.129 and round(d.others[i, 0].real, 1) == -35.1  # the slides' numbers


def test_dialytic_refuses_a_non_square_system():
    with pytest.raises(ValueError, match="power products"):
        poly.dialytic([F1, F2], [[[0]], [[0]]])


def test_slides_homotopy():
    h = poly.solve_homotopy([F1, F2])
    assert len(h.ends) == 8  # total degree 4 * 2
    assert np.sum(h.ends == 0) == 2 and np.sum(h.ends == 1) == 6
    assert len(h.solutions) == 2 and h.real.all()
    want = sorted(np.roots([516.0, 12.0, -7.0]))
    np.testing.assert_allclose(sorted(h.solutions[:, 0].real), want, rtol=1e-12)
    for x in h.solutions:
        np.testing.assert_allclose(x[1], -8.0 / (6 * x[0] + 1), rtol=1e-12)


def _linear_product_system(rng, n, degree):
    """F_i = prod_k (a_ik . x - b_ik): every choice of one factor per equation is a solution."""
    system, factors = [], []
    for i in range(n):
        fac = [(rng.normal(size=n), rng.normal()) for _ in range(degree)]
        factors.append(fac)
        poly_terms = {tuple([0] * n): 1.0}
        for a, b in fac:  # multiply out
            new = {}
            for e, c in poly_terms.items():
                new[e] = new.get(e, 0.0) - b * c
                for j in range(n):
                    e2 = list(e)
                    e2[j] += 1
                    new[tuple(e2)] = new.get(tuple(e2), 0.0) + a[j] * c
            poly_terms = new
        system.append((np.array(list(poly_terms.values())), np.array(list(poly_terms.keys()))))
    import itertools
    roots = []
    for choice in itertools.product(range(degree), repeat=n):
        A = np.array([factors[i][k][0] for i, k in enumerate(choice)])
        b = np.array([factors[i][k][1] for i, k in enumerate(choice)])
        roots.append(np.linalg.solve(A, b))
    return system, np.array(roots)


@pytest.mark.parametrize("n, degree", [(2, 2), (3, 2), (2, 3), (4, 2)])
def test_homotopy_finds_known_roots(n, degree):
    rng = np.random.default_rng(10 * n + degree)
    system, roots = _linear_product_system(rng, n, degree)
    h = poly.solve_homotopy(system)
    assert len(h.ends) == degree ** n and np.all(h.ends == 0)
    assert len(h.solutions) == len(roots) and h.real.all()
    for r in roots:
        assert np.min(np.linalg.norm(h.solutions - r, axis=1)) <= 1e-9 * (1 + np.linalg.norm(r))


def test_product_start_follows_the_degree_in_each_variable():
    """A random multilinear system (degree 1 in each of 3 variables): total degree 27 paths, the
    product start system permanent(ones) = 3! = 6 paths, and both find the same 6 solutions (the
    multihomogeneous Bezout number of such a system); with known roots as above, the product start
    on (degree 2 per variable and in total) gives the same roots as the total degree."""
    rng = np.random.default_rng(31)
    exps = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)])
    system = [(rng.normal(size=8), exps) for _ in range(3)]
    tot = poly.solve_homotopy(system)
    prod = poly.solve_homotopy(system, start="product")
    assert len(tot.ends) == 27 and len(prod.ends) == 6 and np.all(prod.ends == 0)
    assert len(tot.solutions) == len(prod.solutions) == 6
    for x in prod.solutions:
        assert np.min(np.linalg.norm(tot.solutions - x, axis=1)) <= 1e-9 * (1 + np.linalg.norm(x))
    system, roots = _linear_product_system(np.random.default_rng(32), 2, 2)
    h = poly.solve_homotopy(system, start="product")  # degree 2 in each variable: 2! * 2 * 2 = 8
    assert len(h.ends) == 8 and len(h.solutions) == len(roots)
    for r in roots:
        assert np.min(np.linalg.norm(h.solutions - r, axis=1)) <= 1e-9 * (1 + np.linalg.norm(r))
    with pytest.raises(ValueError, match="start"):
        poly.solve_homotopy(system, start="linear")


def test_homotopy_solutions_at_infinity_and_bad_input():
    # x^2 - y = 0, x^2 + y - 2 = 0: x = +-1, y = 1; total degree 4, so two paths go to infinity
    # (where the leading forms x^2 and x^2 share the root x = 0: a double point at infinity).
    h = poly.solve_homotopy([([1.0, -1.0], [[2, 0], [0, 1]]), ([1.0, 1.0, -2.0], [[2, 0], [0, 1], [0, 0]])])
    assert np.sum(h.ends == 0) == 2 and np.sum(h.ends == 1) == 2
    np.testing.assert_allclose(sorted(h.solutions[:, 0].real), [-1.0, 1.0], atol=1e-12)
    with pytest.raises(ValueError, match=r"shape \(k, 1\)"):  # one equation in two variables
        poly.solve_homotopy([([1.0], [[1, 0]])])
    with pytest.raises(ValueError, match="finite"):
        poly.solve_homotopy([([np.nan, 1.0], [[1], [0]])])
    with pytest.raises(ValueError, match="integers"):
        poly.solve_homotopy([([1.0, 1.0], [[1.5], [0]])])
    with pytest.raises(ValueError):
        poly.sylvester_resultant(np.zeros((2, 2)), np.ones((2, 2)))
    with pytest.raises(ValueError):
        poly.matrix_polynomial_eigen([np.eye(2), np.ones((3, 3))])
    for p, q in ((np.zeros((0, 3)), [[1.0, 1.0]]), (np.zeros((2, 0)), [[1.0, 1.0]])):
        with pytest.raises(ValueError, match="empty"):  # used to crash
            poly.sylvester_resultant(p, q)
    with pytest.raises(ValueError, match="empty"):
        poly.matrix_polynomial_eigen([np.zeros((0, 0))] * 2)


def test_matrix_polynomial_eigen_repeated_eigenvalues():
    """(x - 1) I: a double eigenvalue (Eigen's eigenvectors are 0/0 there): finite unit null vectors."""
    x, V, inf = poly.matrix_polynomial_eigen([-np.eye(2), np.eye(2)])
    np.testing.assert_allclose(x, [1.0, 1.0])
    assert np.isfinite(V).all() and np.allclose(np.linalg.norm(V, axis=0), 1.0)


# ---- trigonometric polynomials: real roots on the circle -------------------------------------

def _trig_coefficients(f, n):
    """a (n+1,), b (n,) of a trigonometric polynomial of degree <= n from 4n samples (numpy FFT)."""
    N = 4 * n
    c = np.fft.rfft(f(2 * np.pi * np.arange(N) / N)) / N
    return np.concatenate([[c[0].real], 2 * c[1:n + 1].real]), -2 * c[1:n + 1].imag


def _circle_distance(x, y):
    return np.abs(np.angle(np.exp(1j * (np.asarray(x) - np.asarray(y)))))


@pytest.mark.parametrize("n", [1, 3, 8, 16])
def test_trig_real_roots_of_products_of_sines(n):
    """prod_i sin((theta - r_i) / 2) over 2n roots is a degree-n trigonometric polynomial; some roots
    put in clusters 1e-2 and 1e-4 apart."""
    rng = np.random.default_rng(n)
    for trial in range(20):
        r = (np.arange(2 * n) + rng.uniform(0.2, 0.8, 2 * n)) * np.pi / n  # stratified: separated
        if n >= 3 and trial % 2:
            r[1], r[2] = r[0] + 1e-2, r[0] + 2e-2      # a cluster of three
            r[4] = r[3] + 1e-4                           # a close pair
        r = np.sort(np.mod(r, 2 * np.pi))
        a, b = _trig_coefficients(lambda t: np.prod([np.sin((t - ri) / 2) for ri in r], axis=0), n)
        got = poly.trig_real_roots(a, b)
        assert not got.unresolved
        assert len(got.roots) == 2 * n, (r, got.roots)
        assert np.all(np.diff(got.roots) > 0) and 0 <= got.roots[0] and got.roots[-1] < 2 * np.pi
        # accuracy: to rounding for separated roots, to the coefficients' conditioning in clusters
        err = _circle_distance(got.roots, r)
        gap = np.minimum(_circle_distance(r, np.roll(r, 1)), _circle_distance(r, np.roll(r, -1)))
        assert err[gap > 0.1].max(initial=0) < 1e-9 and err.max() < 1e-6


def test_trig_real_roots_match_the_unit_circle_roots_of_the_z_polynomial():
    """Random coefficients: the real roots are the arguments of the roots of
    z^n p(z) = sum_k ((a_k + i b_k) z^(n-k) + (a_k - i b_k) z^(n+k)) / 2 on |z| = 1 (numpy.roots)."""
    rng = np.random.default_rng(11)
    for _ in range(200):
        n = rng.integers(1, 10)
        a, b = rng.normal(size=n + 1) / np.arange(1, n + 2), rng.normal(size=n) / np.arange(2, n + 2)
        c = np.zeros(2 * n + 1, complex)  # coefficients of z^0 ... z^2n
        c[n] = a[0]
        for k in range(1, n + 1):
            c[n + k] += (a[k] - 1j * b[k - 1]) / 2
            c[n - k] += (a[k] + 1j * b[k - 1]) / 2
        z = np.roots(c[::-1])
        on_circle = np.abs(np.abs(z) - 1) < 1e-6
        if np.any((np.abs(np.abs(z) - 1) < 1e-3) & ~on_circle):
            continue  # a near-real complex pair: ill-posed for this comparison
        want = np.sort(np.mod(np.angle(z[on_circle]), 2 * np.pi))
        got = poly.trig_real_roots(a, b)
        assert len(got.roots) == len(want)
        if len(want):
            assert _circle_distance(got.roots, want).max() < 1e-7


def test_trig_real_roots_double_roots_and_bad_input():
    # (1 - cos(theta - 1)) (2 + cos theta): a double root at theta = 1, reported once and flagged
    a, b = _trig_coefficients(lambda t: (1 - np.cos(t - 1)) * (2 + np.cos(t)), 2)
    got = poly.trig_real_roots(a, b)
    assert len(got.roots) == 1 and got.double_root[0] and abs(got.roots[0] - 1) < 1e-6
    # a nearly double pair (a complex pair within imag_tol of the axis) is one root too
    a, b = _trig_coefficients(lambda t: (1 + 1e-14 - np.cos(t - 1)) * (2 + np.cos(t)), 2)
    assert len(poly.trig_real_roots(a, b).roots) == 1
    assert len(poly.trig_real_roots([0.5, 1.0], [0.0]).roots) == 2        # cos = -1/2
    assert len(poly.trig_real_roots([1.5, 1.0], [0.0]).roots) == 0        # cos = -3/2
    assert len(poly.trig_real_roots([0.0, 0.0], [0.0]).roots) == 0        # identically zero: no roots reported
    with pytest.raises(ValueError, match="n \\+ 1"):
        poly.trig_real_roots([1.0, 2.0, 3.0], [1.0])
    with pytest.raises(ValueError):
        poly.trig_real_roots([1.0, np.nan], [0.0])
    with pytest.raises(ValueError):
        poly.trig_real_roots(np.ones(18), np.ones(17))


def test_trig_real_roots_edge_cases():
    """Found in review: huge coefficients (the error bound overflowed and the search never ended),
    roots reported twice at grid points, a root at exactly 2 pi, more than 2n roots from rounding."""
    for big in (1e300, 3e303):
        a = np.zeros(9)
        a[8] = big
        got = poly.trig_real_roots(a, np.zeros(8))  # cos 8 theta: 16 roots
        assert len(got.roots) == 16
    got = poly.trig_real_roots([0.0, 1e308, 1e308], [0.0, 0.0])  # cos t + cos 2t
    assert len(got.roots) == 3
    got = poly.trig_real_roots([1.0, 1.0], [0.0])  # 1 + cos t: a double root at pi, once
    assert len(got.roots) == 1 and got.double_root[0] and abs(got.roots[0] - np.pi) < 1e-7
    a, b = [0.263667005989078, -0.2636670059890779], [0.42482903614601897]
    got = poly.trig_real_roots(a, b)
    assert np.all((got.roots >= 0) & (got.roots < 2 * np.pi)) and len(got.roots) == 2
    # a cluster of four 3e-4 apart next to separated roots: never more than 2n, the separated kept
    r = np.array([1, 1.0003, 1.0006, 1.0009, 3, 5])
    a, b = _trig_coefficients(lambda t: np.prod([np.sin((t - ri) / 2) for ri in r], axis=0), 3)
    got = poly.trig_real_roots(a, b)
    assert len(got.roots) <= 6 and _circle_distance(got.roots[:, None], [3, 5]).min(axis=0).max() < 1e-9
    # imag_tol: a complex pair 1.4e-4 off the axis is a double root for imag_tol = 1e-3, none for 1e-6
    a, b = [1 + 1e-8, -np.cos(1.0)], [-np.sin(1.0)]
    assert len(poly.trig_real_roots(a, b, imag_tol=1e-3).roots) == 1
    assert len(poly.trig_real_roots(a, b, imag_tol=1e-6).roots) == 0
    assert poly.trig_real_roots([0.0, 0.0], [0.0]).unresolved  # p = 0: every theta
    with pytest.raises(ValueError, match="imag_tol"):
        poly.trig_real_roots([1.0, 1.0], [0.0], imag_tol=-1.0)
