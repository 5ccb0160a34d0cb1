"""General 6R inverse kinematics by Raghavan–Roth elimination (ik.general_6r).

Checks: the Manocha–Canny arm has poses with 16 real solutions, all returned and verified; random
general 6R arms give back the generating q with every solution verified, and the determinant and
eigenvalue root finders agree on every pose; the number of real
solutions equals that of a homotopy continuation (screwkit.poly) on the same reduced equations,
built here independently; arms with a closed-form family go through it; bad input is refused."""

import itertools

import numpy as np
import pytest

from screwkit import Chain, ik, robots

import homotopy_oracle as oracle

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


# ---- the same reduced equations, built independently in homotopy_oracle.py, solved by homotopy

def _dh(a, alpha, d, i, c, s):
    ca, sa = np.cos(alpha[i]), np.sin(alpha[i])
    return np.array([[c, -s * ca, s * sa, a[i] * c], [s, c * ca, -c * sa, a[i] * s], [0, sa, ca, d[i]], [0, 0, 0, 1]])


def reduced_left(a, alpha, d, rng, phi=0.0):
    """The left side A3 A4 A5 (DH: A_i = Rz(theta_i) X_i) of the first grouping."""
    return oracle.reduced_left([_dh(a, alpha, d, i, 1.0, 0.0) for i in (2, 3, 4)], rng, phi)


def reduced_system(a, alpha, d, T, rng, L):
    """Its right side A2^-1 A1^-1 T A6^-1 = X1^-1 Rz(-theta2) X0^-1 Rz(-theta1) T X5^-1."""
    X = [_dh(a, alpha, d, i, 1.0, 0.0) for i in range(6)]
    return oracle.reduced_system(oracle.inv(X[1]), oracle.inv(X[0]), T @ oracle.inv(X[5]), rng, L)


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
        real, conclusive = oracle.homotopy_real(reduced_system(a, alpha, d, T, rng, L), rng)
        got = oracle.angles(real)
        if not conclusive:
            real90, _ = oracle.homotopy_real(reduced_system(a, alpha, d, T, rng, L90), rng, np.pi / 2)
            for r in oracle.angles(real90):  # merged: the same solution in both charts is one
                if not any(np.abs(np.angle(np.exp(1j * (np.array(r) - np.array(g))))).max() <= 1e-5 for g in got):
                    got.add(r)
        return len(got), len(oracle.angles(s[2:5] for s in sols))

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
    with pytest.raises(ValueError, match="prismatic joint as its root"):  # its family makes that grouping degenerate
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
