"""General 6R inverse kinematics by Raghavan–Roth elimination (ik.general_6r).

Checks: the Manocha–Canny arm has poses with 16 real solutions, all returned and verified; random
general 6R arms give back the generating q with every solution verified, and the determinant and
eigenvalue root finders agree on every pose; the number of real
solutions equals that of a homotopy continuation (screwkit.poly) on the same reduced equations,
built here independently; arms with a closed-form family go through it; bad input is refused."""

import itertools

import numpy as np
import pytest

from screwkit import Chain, ik, poly, robots

POS_TOL = 1e-10   # x reach
ROT_TOL = 1e-10


def dh_chain(a, alpha, d):
    return Chain.from_dh(a, alpha, d, [0.0] * 6, "RRRRRR", convention="standard")


def random_arm(rng):
    return rng.uniform(-1, 1, 6), rng.uniform(-np.pi, np.pi, 6), rng.uniform(-1, 1, 6)


def verify(chain, sols, T, reach):
    for q in sols:
        F = chain.fk(q)
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= POS_TOL * reach
        R = F[:3, :3].T @ T[:3, :3]
        assert np.linalg.norm([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2 <= ROT_TOL
    if len(sols) > 1:  # distinct
        for i, j in itertools.combinations(range(len(sols)), 2):
            assert np.abs(np.angle(np.exp(1j * (sols[i] - sols[j])))).max() > 1e-7


def found(sols, q, tol=1e-7):
    return len(sols) > 0 and np.abs(np.angle(np.exp(1j * (sols - q)))).max(axis=1).min() <= tol


def test_manocha_canny_arm_has_16_solutions():
    a, d = [0.3, 1, 0, 1.5, 0, 0], [0, 0, 0.2, 0, 0, 0]
    alpha = [np.pi / 2, 1, np.pi / 2, 1, np.pi / 2, 1]
    chain = dh_chain(a, alpha, d)
    assert ik.classify(chain).family == "none"
    rng = np.random.default_rng(16)
    counts = []
    for _ in range(200):
        q = rng.uniform(-np.pi, np.pi, 6)
        T = chain.fk(q)
        sols = ik.general_6r(chain, T)
        verify(chain, sols, T, 3.0)
        assert found(sols, q)
        counts.append(len(sols))
        if len(sols) == 16:
            break
    assert counts[-1] == 16, f"no pose with 16 real solutions in {len(counts)} tries: {counts}"
    assert all(c % 2 == 0 for c in counts)  # real roots of a real degree-16 polynomial: even


def _same_set(A, B, tol=1e-7):
    return len(A) == len(B) and all(found(B, a, tol) for a in A)


def test_random_general_arms():
    """200 random arms x 50 poses: the generating q is among the solutions, every one verified,
    and the determinant path (det M(theta3) as a trigonometric polynomial) and the eigenvalue path
    (24 x 24 companion / QZ of M(x3)) — two independent root finders on M — give the same set."""
    rng = np.random.default_rng(6)
    for _ in range(200):
        a, alpha, d = random_arm(rng)
        chain = dh_chain(a, alpha, d)
        by_eigenvalues = ik.General6R(chain, method="eigenvalues")
        reach = np.abs(a).sum() + np.abs(d).sum()
        for _ in range(50):
            q = rng.uniform(-np.pi, np.pi, 6)
            T = chain.fk(q)
            sols = ik.general_6r(chain, T)
            assert sols.shape[1] == 6 and len(sols) <= 16
            verify(chain, sols, T, reach)
            assert found(sols, q), (a, alpha, d, q)
            assert _same_set(sols, by_eigenvalues.solve(T)), (a, alpha, d, q)


def test_methods():
    chain = dh_chain([0.3, 1, 0, 1.5, 0, 0], [np.pi / 2, 1, np.pi / 2, 1, np.pi / 2, 1], [0, 0, 0.2, 0, 0, 0])
    assert ik.General6R(chain).method == "determinant"  # 'auto' resolved: this arm's roots are resolved
    assert ik.General6R(chain, method="determinant").method == "determinant"
    assert ik.General6R(chain, method="eigenvalues").method == "eigenvalues"
    with pytest.raises(ValueError, match="method"):
        ik.General6R(chain, method="qz")


# ---- the same reduced equations, built here independently, solved by homotopy ---------------

def _dh(a, alpha, d, i, c, s):
    ca, sa = np.cos(alpha[i]), np.sin(alpha[i])
    return np.array([[c, -s * ca, s * sa, a[i] * c], [s, c * ca, -c * sa, a[i] * s], [0, sa, ca, d[i]], [0, 0, 0, 1]])


def _inv(M):
    out = np.eye(4)
    out[:3, :3] = M[:3, :3].T
    out[:3, 3] = -M[:3, :3].T @ M[:3, 3]
    return out


def _quantities(M):
    l, p = M[:3, 2], M[:3, 3]
    return np.concatenate([l, p, [p @ p, p @ l], np.cross(p, l), (p @ p) * l - 2 * (p @ l) * p])


def _prod(ca, sa, cb, sb):
    return np.array([sa * sb, sa * cb, ca * sb, ca * cb, sa, ca, sb, cb, 1.0])


def reduced_left(a, alpha, d, rng, phi=0.0):
    """The left side A3 A4 A5 (DH) in (1, c3, s3) x X45 of theta_i - phi (i = 3, 4, 5), fitted from
    random samples (least squares)."""
    S = rng.uniform(-np.pi, np.pi, (80, 3))
    BL = np.array([np.concatenate([_prod(np.cos(t4), np.sin(t4), np.cos(t5), np.sin(t5)) * f
                                   for f in (1, np.cos(t3), np.sin(t3))]) for t3, t4, t5 in S])
    YL = np.array([_quantities(_dh(a, alpha, d, 2, np.cos(t3 + phi), np.sin(t3 + phi))
                               @ _dh(a, alpha, d, 3, np.cos(t4 + phi), np.sin(t4 + phi))
                               @ _dh(a, alpha, d, 4, np.cos(t5 + phi), np.sin(t5 + phi))) for t3, t4, t5 in S])
    return np.linalg.lstsq(BL, YL, rcond=None)[0].T


def reduced_system(a, alpha, d, T, rng, L):
    """Sigma(theta3) X45 = 0 (6 equations) in half-angle tangents x3, x4, x5 as polynomials: the
    right side A2^-1 A1^-1 T A6^-1 fitted from random samples like the left side L."""
    S2 = rng.uniform(-np.pi, np.pi, (40, 2))
    BR = np.array([_prod(np.cos(t1), np.sin(t1), np.cos(t2), np.sin(t2)) for t1, t2 in S2])
    T6 = T @ _inv(_dh(a, alpha, d, 5, 1.0, 0.0))
    YR = np.array([_quantities(_inv(_dh(a, alpha, d, 1, np.cos(t2), np.sin(t2))) @ _inv(_dh(a, alpha, d, 0, np.cos(t1), np.sin(t1))) @ T6)
                   for t1, t2 in S2])
    R = np.linalg.lstsq(BR, YR, rcond=None)[0].T
    A0, A1, A2 = L[:, :9].copy(), L[:, 9:18], L[:, 18:]
    A0[:, 8] -= R[:, 8]
    N = np.linalg.svd(R[:, :8])[0][:, 8:].T
    S0, S1, S2m = N @ A0, N @ A1, N @ A2
    # (1 + x3^2)(1 + x4^2)(1 + x5^2) Sigma X45: c = (1 - x^2), s = 2x, 1 = (1 + x^2) per factor
    s_, c_, o_ = [0, 2, 0], [1, 0, -1], [1, 0, 1]
    pairs = [(s_, s_), (s_, c_), (c_, s_), (c_, c_), (s_, o_), (c_, o_), (o_, s_), (o_, c_), (o_, o_)]
    eqs = []
    for r in range(6):
        terms = {}
        for col, (u, v) in enumerate(pairs):
            for f3, Sk in ((o_, S0), (c_, S1), (s_, S2m)):
                coef = Sk[r, col]
                for i3, w3 in enumerate(f3):
                    for i4, w4 in enumerate(u):
                        for i5, w5 in enumerate(v):
                            if w3 * w4 * w5:
                                terms[(i3, i4, i5)] = terms.get((i3, i4, i5), 0.0) + coef * w3 * w4 * w5
        eqs.append(terms)
    return eqs


def _as_system(eqs):
    return [(np.array(list(t.values())), np.array(list(t.keys()))) for t in eqs]


def _eval(terms, x):
    return sum(c * np.prod(np.power(x, e)) for e, c in terms.items())


def _homotopy_real(eqs, rng, phi=0.0):
    """Real (theta3, theta4, theta5) of the 6 equations (in the half-angle tangents of theta - phi):
    three random combinations (degree 2 in each of x3, x4, x5: 48 paths from the product start
    system), the real endpoints kept when all 6 equations hold; and whether the chart was
    conclusive (no path at infinity or failed, no tangent beyond 100: theta - phi near pi)."""
    W = rng.normal(size=(3, 6))
    combo = []
    for w in W:
        t = {}
        for wk, e in zip(w, eqs):
            for key, c in e.items():
                t[key] = t.get(key, 0.0) + wk * c
        combo.append(t)
    h = poly.solve_homotopy(_as_system(combo), seed=3, start="product")
    size = max(max(abs(c) for c in e.values()) for e in eqs)
    real = []
    for x, is_real in zip(h.solutions, h.real):
        if not is_real:
            continue
        xr = x.real
        scale = size * np.prod(1 + xr ** 2)
        if max(abs(_eval(e, xr)) for e in eqs) <= 1e-7 * scale:
            real.append(2 * np.arctan(xr) + phi)
    conclusive = np.all(h.ends == 0) and np.all(np.abs(h.solutions) <= 100)
    return real, conclusive


def _angles(rows):
    return {tuple(np.round(np.angle(np.exp(1j * np.array(r))), 6)) for r in rows}


def test_solution_count_equals_homotopy_on_the_same_equations():
    """The 200 arms x 50 poses of test_random_general_arms: general_6r's distinct (theta3, theta4,
    theta5) are as many as the homotopy's real solutions of the same reduced equations, built here
    independently (two poses at a time: solve_homotopy releases the GIL). Where the half-angle
    chart is inconclusive (a solution with theta near pi has a huge tangent and may end a path at
    infinity) the homotopy also runs in the chart turned by pi/2, and the two charts' solutions are
    merged."""
    from concurrent.futures import ThreadPoolExecutor

    def one_pose(args):
        a, alpha, d, q, L, L90, seed = args
        rng = np.random.default_rng(seed)
        chain = dh_chain(a, alpha, d)
        T = chain.fk(q)
        sols = ik.general_6r(chain, T)
        real, conclusive = _homotopy_real(reduced_system(a, alpha, d, T, rng, L), rng)
        got = _angles(real)
        if not conclusive:
            real90, _ = _homotopy_real(reduced_system(a, alpha, d, T, rng, L90), rng, np.pi / 2)
            for r in _angles(real90):  # merged: the same solution in both charts is one
                if not any(np.abs(np.angle(np.exp(1j * (np.array(r) - np.array(g))))).max() <= 1e-5 for g in got):
                    got.add(r)
        return len(got), len(_angles(s[2:5] for s in sols))

    rng = np.random.default_rng(6)
    cases = []
    for k in range(200):
        a, alpha, d = random_arm(rng)
        L = reduced_left(a, alpha, d, np.random.default_rng(1000 + k))
        L90 = reduced_left(a, alpha, d, np.random.default_rng(5000 + k), np.pi / 2)
        for j in range(50):
            cases.append((a, alpha, d, rng.uniform(-np.pi, np.pi, 6), L, L90, 100 * k + j))
    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(one_pose, cases))
    assert len(results) == 10_000
    bad = [(i, r) for i, r in enumerate(results) if r[0] != r[1]]
    assert not bad, bad[:5]


def test_closed_form_arms_go_through_the_closed_form_solver():
    """general_6r is solve(limits=False): the closed form for arms that have one (the elimination
    itself, with a regular grouping of their joints, is checked against it in test_special_6r)."""
    rng = np.random.default_rng(8)
    for name in ("puma560", "kuka_kr16", "ur5"):
        chain = robots.get(name)
        assert ik.General6R(chain).roles[5] in range(6)
        for _ in range(5):
            T = chain.fk(rng.uniform(-np.pi, np.pi, 6))
            np.testing.assert_array_equal(ik.general_6r(chain, T), ik.solve(chain, T, limits=False))


def test_bad_input():
    chain = robots.get("general_6r")
    with pytest.raises(ValueError):
        ik.general_6r(chain, np.eye(3))
    T = chain.fk(np.zeros(6))
    T[0, 0] = np.nan
    with pytest.raises(ValueError):
        ik.general_6r(chain, T)
    with pytest.raises(ValueError, match="revolute"):
        ik.General6R(robots.get("stanford_arm"))


def test_two_solutions_sharing_theta3():
    """Poses where two solutions have the same theta3 (found in review): a double eigenvalue with a
    two-dimensional null space of M(x3); rotating the pose about axis 1 keeps the coincidence."""
    a = [0.5792645142429602, -0.6178380007041495, 0.6463476022993146, 0.11633946464444223, -0.7929618612278719,
         0.9361135348363052]
    alpha = [-0.553852944350814, -0.15452751107285856, 1.7873292379997725, 2.9194022076263426, -1.5988285930697768,
             -2.2860396580180105]
    d = [0.48946179060164297, 0.35407501578661527, -0.10695891360259324, 0.2952137985792269, 0.8882999612790035,
         0.6838219567799395]
    qa = np.array([0.6109636222114498, 2.5768801998681132, 2.6297944225778416, 2.052596644685962, -2.629808683194364,
                   0.19115444378108895])
    chain = dh_chain(a, alpha, d)
    reach = np.abs(a).sum() + np.abs(d).sum()
    for e in np.linspace(-np.pi, np.pi, 60):
        q = qa.copy()
        q[0] += e
        T = chain.fk(q)
        sols = ik.general_6r(chain, T)
        assert len(sols) == 2 and abs(sols[0, 2] - sols[1, 2]) < 1e-6
        verify(chain, sols, T, reach)
        assert found(sols, q)


def test_unreachable_and_overflowing_poses_in_a_batch():
    """A translation so large that p.p overflows is unreachable: no rows, in solve and in a threaded
    batch (an exception in a worker thread used to terminate the process)."""
    a, d = [0.3, 1, 0, 1.5, 0, 0], [0, 0, 0.2, 0, 0, 0]
    chain = dh_chain(a, [np.pi / 2, 1, np.pi / 2, 1, np.pi / 2, 1], d)
    far = chain.fk(np.zeros(6))
    far[0, 3] = 1e160
    assert ik.solve(chain, far).shape == (0, 6)
    near = chain.fk(np.full(6, 0.4))
    S, idx = ik.solve_batch(chain, np.stack([far, near, far]), num_threads=3, limits=False)
    assert set(idx.tolist()) == {1} and found(S, np.full(6, 0.4))


def test_theta3_at_the_half_angle_singularity():
    """theta3' = pi (theta3 = the solver's internal offset (sqrt 5 - 1)/2 + pi), where the half-angle
    tangent x3 is infinite: the determinant path works on the circle and finds it; so does the
    eigenvalue path (an eigenvalue at infinity of the QZ pencil)."""
    a, d = [0.3, 1, 0, 1.5, 0, 0], [0, 0, 0.2, 0, 0, 0]
    chain = dh_chain(a, [np.pi / 2, 1, np.pi / 2, 1, np.pi / 2, 1], d)
    rng = np.random.default_rng(12)
    for method in ("determinant", "eigenvalues"):
        g = ik.General6R(chain, method=method)
        for _ in range(10):
            q = rng.uniform(-np.pi, np.pi, 6)
            q[2] = 0.5 * (np.sqrt(5) - 1) + np.pi
            T = chain.fk(q)
            sols = g.solve(T)
            verify(chain, sols, T, 3.0)
            assert found(sols, q), method


def test_arms_near_a_closed_form_family():
    """A PUMA 560 with its DH parameters perturbed by 1e-2 ... 1e-8 (a calibrated arm: wrist axes
    that nearly meet, shoulder axes nearly parallel) has no family to 1e-9; the groupings of the
    elimination that degenerate on the PUMA are ill-conditioned there, and the best-conditioned
    one is used. Every solution verified; the generating q found in every pose (the larger sweep
    is test_special_6r.test_calibrated_arms_complete)."""
    t = robots.dh_table("puma560")
    rng = np.random.default_rng(14)
    for eps in (1e-2, 1e-3, 1e-4, 1e-6, 1e-8):
        hits = total = 0
        for _ in range(3):
            a = np.array(t.a) + eps * rng.normal(size=6)
            alpha = np.array(t.alpha) + eps * rng.normal(size=6)
            d = np.array(t.d) + eps * rng.normal(size=6)
            chain = dh_chain(a, alpha, d)
            assert ik.classify(chain).family == "none"
            reach = np.abs(a).sum() + np.abs(d).sum()
            for _ in range(100):
                q = rng.uniform(-np.pi, np.pi, 6)
                T = chain.fk(q)
                sols = ik.general_6r(chain, T)
                verify(chain, sols, T, reach)
                hits += found(sols, q)
                total += 1
        assert hits == total, (eps, hits, total)


def test_units_do_not_matter():
    """The same random arms in km, m and mm (found in review: the 14 quantities mix lengths to the
    first, second and third powers; unscaled, an arm in mm lost solutions): the same angles."""
    rng = np.random.default_rng(15)
    for _ in range(20):
        a, alpha, d = random_arm(rng)
        q = rng.uniform(-np.pi, np.pi, 6)
        ref = ik.General6R(dh_chain(a, alpha, d)).solve(dh_chain(a, alpha, d).fk(q))
        for s in (1e-3, 1e3):
            chain = dh_chain(s * a, alpha, s * d)
            for method in ("determinant", "eigenvalues"):
                sols = ik.General6R(chain, method=method).solve(chain.fk(q))
                assert _same_set(sols, ref, 1e-9), (s, method)
