"""Inverse kinematics of 6R arms with special axes but no closed-form family (issue 19): commercial
arms from their makers' URDFs, random arms with a_i = 0, alpha_i = 0 or pi, d_i = 0 in every
position and in pairs, and calibrated (perturbed) industrial arms. Every pose's generating q must
be among the solutions, every row must reproduce the pose, and the solution sets must agree with
independent methods: the elimination with another joint eliminated, and Newton from many starts."""

import numpy as np
import pytest

import screwkit as sk
from screwkit import ik, robots

from commercial_arms import ARMS, arm


def _wrapped(d):
    return np.abs(np.remainder(d + np.pi, 2 * np.pi) - np.pi)


def _reach(chain):
    frames = [np.eye(4)] + list(chain.link_poses(np.zeros(chain.dof))) + [chain.fk(np.zeros(chain.dof))]
    return sum(np.linalg.norm(b[:3, 3] - a[:3, 3]) for a, b in zip(frames, frames[1:]))


def _pose_error(chain, q, T, reach):
    F = chain.fk(q)
    dR = F[:3, :3].T @ T[:3, :3]
    w = 0.5 * np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]])
    angle = np.arctan2(np.linalg.norm(w), (np.trace(dR) - 1) / 2)  # accurate near 0, unlike arccos
    return max(np.linalg.norm(F[:3, 3] - T[:3, 3]) / reach, angle)


def _check_pose(chain, q, S, reach, limits=False):
    """The generating q is a row (up to 2 pi unless limits), every row reproduces fk(q)."""
    T = chain.fk(q)
    assert len(S) > 0, q
    d = np.abs(S - q) if limits else _wrapped(S - q)
    assert d.max(axis=1).min() <= 1e-6, (q, S)
    for s in S:
        assert _pose_error(chain, s, T, reach) <= 2e-10, (q, s)


def _sample_q(chain, rng, k):
    lo = np.maximum(chain.lower, -np.pi)
    hi = np.minimum(chain.upper, np.pi)
    lo = np.where(hi - lo < 0.5, chain.lower, lo)
    hi = np.where(hi - lo < 0.5, chain.upper, hi)
    return rng.uniform(lo, hi, (k, 6))


@pytest.mark.parametrize("name", list(ARMS))
def test_commercial_arm_every_pose_solved(name):
    chain = arm(name)
    assert ik.classify(chain).family == "none"
    reach = _reach(chain)
    rng = np.random.default_rng(19)
    Q = _sample_q(chain, rng, 400)
    sols, index = ik.solve_batch(chain, np.array([chain.fk(q) for q in Q]), limits=False)
    for i, q in enumerate(Q):
        _check_pose(chain, q, sols[index == i], reach)
    for q in Q[:100]:  # with the arm's own limits: q itself (inside them) is a row
        S = ik.solve(chain, chain.fk(q))
        _check_pose(chain, q, S, reach, limits=True)
        assert np.all(S >= chain.lower - 1e-12) and np.all(S <= chain.upper + 1e-12)


@pytest.mark.parametrize("name", list(ARMS))
def test_groupings_agree(name):
    """Each grouping of the joints that is regular for the arm (another joint eliminated, the loop
    opened elsewhere) is an independent elimination: all give the same solution sets."""
    chain = arm(name)
    solvers = []
    for e in range(6):
        try:
            solvers.append(ik.General6R(chain, eliminate=e))
        except ValueError:
            pass
    assert len(solvers) >= 2
    rng = np.random.default_rng(5)
    for q in _sample_q(chain, rng, 40):
        T = chain.fk(q)
        sets = [g.solve(T) for g in solvers]
        for S in sets[1:]:
            assert len(S) == len(sets[0]), (q, [len(s) for s in sets])
            for s in S:
                assert _wrapped(sets[0] - s).max(axis=1).min() <= 1e-6


@pytest.mark.parametrize("name", ["fanuc_crx10ia", "yaskawa_hc10", "rokae_xmate_cr7"])
def test_paired_solutions_by_the_square_determinant(name):
    """On these arms every solution has a partner with the same last two joints (a symmetry of the
    geometry); the default solver eliminates so that its root is such a joint, where det M is a
    perfect square. Over 3 000 poses its solution sets hold those of the eigenvalue method with
    another joint eliminated (root joint 1, 0-based, where the partners differ) and are as large in all but
    a few (where the other misses some at near-singular clusters: e.g. 4 of 12 exact rows, pose
    1487 of the HC10's); every row reproduces the pose, and its partner is a row too."""
    chain = arm(name)
    reach = _reach(chain)
    square = ik.General6R(chain)
    assert square.roles[2] in (4, 5), square.roles
    other = ik.General6R(chain, method="eigenvalues", eliminate=4)
    assert other.roles[2] not in (4, 5)
    rng = np.random.default_rng(23)
    Ts = chain.fk_batch(rng.uniform(-np.pi, np.pi, (3000, 6)))
    more = 0
    for T in Ts:
        S, R = square.solve(T), other.solve(T)
        assert len(S) >= len(R), (T, len(S), len(R))
        more += len(S) > len(R)
        for r in R:
            assert _wrapped(S - r).max(axis=1).min() <= 1e-6
        for s in S:
            assert _pose_error(chain, s, T, reach) <= 2e-10
            partners = _wrapped(S[:, 4:] - s[4:]).max(axis=1) <= 1e-8
            assert partners.sum() >= 2, s  # itself and its partner
    assert more <= 3


@pytest.mark.parametrize("name", ["fanuc_crx10ia", "yaskawa_hc10", "rokae_xmate_cr7"])
def test_paired_arms_at_special_joint_values(name):
    """One joint at 0, +-pi/2 or pi (clusters of double roots, where a root's eigenvalues give more
    candidates than there is room for: this once overran a buffer and crashed): every row
    reproduces the pose. (Not yet complete there: README, "What remains".)"""
    chain = arm(name)
    reach = _reach(chain)
    rng = np.random.default_rng(31)
    for j in range(6):
        for v in (0.0, np.pi / 2, np.pi, -np.pi / 2):
            Q = rng.uniform(-np.pi, np.pi, (40, 6))
            Q[:, j] = v
            for q in Q:
                T = chain.fk(q)
                S = ik.solve(chain, T, limits=False)
                for s in S:
                    assert _pose_error(chain, s, T, reach) <= 2e-10, (j, v, q)


def _newton_multistart(chain, T, rng, starts=150, iters=40):
    """Solutions found by damped Newton on fk from random starts (independent of any elimination)."""
    found = []
    reach = _reach(chain)
    for q in rng.uniform(-np.pi, np.pi, (starts, 6)):
        for _ in range(iters):
            F = chain.fk(q)
            dR = T[:3, :3] @ F[:3, :3].T
            w = 0.5 * np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]])
            V = np.r_[w, T[:3, 3] - F[:3, 3] - np.cross(w, F[:3, 3])]
            if np.linalg.norm(V) < 1e-13:
                break
            J = chain.jacobian_space(q)
            q = q + np.linalg.lstsq(J, V, rcond=1e-10)[0] * (1.0 if np.linalg.norm(V) < 0.1 else 0.5)
        if _pose_error(chain, q, T, reach) <= 1e-10 and np.linalg.svd(chain.jacobian_space(q))[1][-1] > 1e-6:
            found.append(np.remainder(q + np.pi, 2 * np.pi) - np.pi)
    return found


@pytest.mark.parametrize("name", list(ARMS))
def test_newton_from_many_starts_finds_nothing_more(name):
    chain = arm(name)
    rng = np.random.default_rng(11)
    for q in _sample_q(chain, rng, 3):
        T = chain.fk(q)
        S = ik.solve(chain, T, limits=False)
        for s in _newton_multistart(chain, T, rng):
            assert _wrapped(S - s).max(axis=1).min() <= 1e-6, (q, s)


def test_issue_example_a0_zero():
    t = robots.dh_table("general_6r", seed=0)
    a = t.a.copy()
    a[0] = 0
    chain = sk.Chain.from_dh(a, t.alpha, t.d, t.theta_offset)
    q = np.full(6, 0.4)
    _check_pose(chain, q, ik.solve(chain, chain.fk(q), limits=False), _reach(chain))


SPECIAL_KINDS = ("a0", "alpha0", "alphapi", "d0")


def _special_arm(rng, k):
    """A random standard-DH 6R arm with 1 to 3 special parameters (a_i = 0, alpha_i = 0 or pi,
    d_i = 0) at random positions; the arm index k cycles every single kind through every position."""
    sign = rng.choice([-1.0, 1.0], 6)
    a, alpha, d = rng.uniform(0.1, 0.5, 6), sign * rng.uniform(0.4, np.pi - 0.4, 6), rng.uniform(0.1, 0.5, 6)
    picks = [(SPECIAL_KINDS[k % 4], (k // 4) % 6)]
    for _ in range(rng.integers(0, 3)):
        picks.append((SPECIAL_KINDS[rng.integers(4)], int(rng.integers(6))))
    for kind, i in picks:
        if kind == "a0":
            a[i] = 0.0
        elif kind == "alpha0":
            alpha[i] = 0.0
        elif kind == "alphapi":
            alpha[i] = np.pi
        else:
            d[i] = 0.0
    return a, alpha, d, picks


def _degenerate(chain, rng):
    """Rank of J_s below 6 at random configurations: not a 6-DOF positioning chain."""
    return all(np.linalg.svd(chain.jacobian_space(q))[1][-1] < 1e-8 for q in rng.uniform(-np.pi, np.pi, (3, 6)))


def test_random_special_geometry_arms():
    rng = np.random.default_rng(2019)
    solved = 0
    for k in range(144):
        a, alpha, d, picks = _special_arm(rng, k)
        chain = sk.Chain.from_dh(a, alpha, d, rng.uniform(-np.pi, np.pi, 6))
        try:
            solver = ik.Solver(chain)
        except ValueError as e:
            assert _degenerate(chain, rng), (picks, str(e))
            continue
        solved += 1
        reach = _reach(chain)
        Q = rng.uniform(-np.pi, np.pi, (25, 6))
        sols, index = solver.solve_batch(np.array([chain.fk(q) for q in Q]), 0, False)
        for i, q in enumerate(Q):
            if np.linalg.svd(chain.jacobian_space(q))[1][-1] < 1e-7:
                continue  # a singular configuration of this arm: its own tests cover those
            _check_pose(chain, q, sols[index == i], reach)
    assert solved >= 100


CALIBRATED_BASES = ("puma560", "ur5", "ur10", "kuka_kr16", "abb_irb140")
CALIBRATION_SIZES = (1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1)


def _calibrated(name, size, rng):
    t = robots.dh_table(name)
    p = lambda x: x + size * rng.normal(size=6)  # noqa: E731
    return sk.Chain.from_dh(p(t.a), p(t.alpha), p(t.d), p(t.theta_offset), t.joint_types,
                            convention=t.convention, base=t.base, tool=t.tool)


@pytest.mark.parametrize("name", CALIBRATED_BASES)
def test_calibrated_arms_complete(name):
    """DH perturbed by N(0, size^2) in every parameter (a calibrated arm near a closed-form
    family): the generating q is found in every one of 2 000 poses per size."""
    rng = np.random.default_rng(9005)
    for size in CALIBRATION_SIZES:
        chain = _calibrated(name, size, rng)
        reach = _reach(chain)
        Q = rng.uniform(-np.pi, np.pi, (2000, 6))
        sols, index = ik.solve_batch(chain, np.array([chain.fk(q) for q in Q]), limits=False)
        counts = np.bincount(index, minlength=len(Q))
        starts = np.r_[0, np.cumsum(counts)[:-1]]
        for i, q in enumerate(Q):
            S = sols[starts[i]:starts[i] + counts[i]]
            assert len(S) and _wrapped(S - q).max(axis=1).min() <= 1e-6, (name, size, q)
        for i in rng.choice(len(Q), 50, replace=False):
            T = chain.fk(Q[i])
            for s in sols[starts[i]:starts[i] + counts[i]]:
                assert _pose_error(chain, s, T, reach) <= 2e-10


def _prismatic_arm(rng):
    """A random standard-DH RRPRRR arm (joint 3 prismatic, as the Stanford arm)."""
    a, alpha, d = rng.uniform(-0.5, 0.5, 6), rng.uniform(-np.pi, np.pi, 6), rng.uniform(-0.5, 0.5, 6)
    return sk.Chain.from_dh(a, alpha, d, rng.uniform(-np.pi, np.pi, 6), "RRPRRR")


def test_prismatic_root_arms():
    """RRPRRR arms with random DH: the general elimination with joint 3's displacement d3 as its root
    (M(d3) = M0 + d3 M1 + d3^2 M2, eigenvalues of d3 = sigma + 1/y): every generating q found, every
    row verified, and on two poses per arm the count equals the homotopy oracle's (the reduced
    equations in d3, built in homotopy_oracle.py)."""
    import homotopy_oracle as oracle

    rng = np.random.default_rng(3030)
    counts = []
    for _ in range(30):
        chain = _prismatic_arm(rng)
        g = ik.General6R(chain)
        assert g.roles[2] == 2 and g.method == "eigenvalues"
        reach = _reach(chain)
        Q = rng.uniform(-np.pi, np.pi, (40, 6))
        Q[:, 2] = rng.uniform(-0.5, 0.5, 40)
        for i, q in enumerate(Q):
            S = ik.solve(chain, chain.fk(q), limits=False)
            _check_pose(chain, q, S, reach)
            if i < 2:
                r = g.roles
                n = oracle.count_for_grouping(chain, chain.fk(q), r, np.random.default_rng(i))
                assert n == len(oracle.angles(g.solve(chain.fk(q))[:, [r[2], r[3], r[4]]])) == len(S), q
                counts.append(n)
    assert max(counts) >= 6
    with pytest.raises(ValueError, match="eigenvalues"):
        ik.General6R(_prismatic_arm(rng), method="determinant")
    t = robots.dh_table("stanford_arm")
    with pytest.raises(ValueError, match="two or more prismatic"):
        ik.General6R(sk.Chain.from_dh(t.a, t.alpha, t.d, t.theta_offset, "RPPRRR"))


def test_calibrated_stanford_arm():
    """The Stanford arm (RRPRRR) with DH perturbed by N(0, size^2), 2 000 poses per size: 100% of the
    generating q found. Within 5e-4 of its family the family's closed form on the chain itself
    (Newton-polished, with more starts at its folds and near its singular sets), within 5e-2 that
    and the elimination with d3 as the root (where the closed form is in doubt; beyond 1e-2
    always), beyond it the elimination alone."""
    t = robots.dh_table("stanford_arm")
    rng = np.random.default_rng(4242)
    for size in CALIBRATION_SIZES:
        p = lambda x: x + size * rng.normal(size=6)  # noqa: E731
        chain = sk.Chain.from_dh(p(t.a), p(t.alpha), p(t.d), p(t.theta_offset), t.joint_types)
        route = ik.Solver(chain).route
        assert route == "near family" if size <= 1e-4 else route == "elimination" if size >= 1e-1 else \
            route in ("near family", "elimination and near family"), (size, route)
        Q = rng.uniform(-np.pi, np.pi, (2000, 6))
        Q[:, 2] = rng.uniform(0.3, 0.8, 2000)
        sols, index = ik.solve_batch(chain, chain.fk_batch(Q), limits=False)
        for i, q in enumerate(Q):
            S = sols[index == i]
            assert len(S) and _wrapped(S - q).max(axis=1).min() <= 1e-6, (size, route, q)


def test_near_family_first_loses_no_row_of_the_elimination():
    """A PUMA calibrated by 1e-6 ... 1e-4 (its elimination needs the eigenvalue method): the family's
    closed form on the chain goes first and the elimination only solves the poses in doubt; every
    row General6R finds on its own is among ik.solve's, on 300 poses per size."""
    rng = np.random.default_rng(616)
    routed = 0
    for size in (1e-6, 1e-5, 1e-4, 1e-4, 1e-4):
        chain = _calibrated("puma560", size, rng)
        if ik.Solver(chain).route != "elimination and near family":
            continue  # (a draw whose survey chose the determinant: the elimination alone)
        routed += 1
        g = ik.General6R(chain)
        for q in rng.uniform(-np.pi, np.pi, (300, 6)):
            T = chain.fk(q)
            S, G = ik.solve(chain, T, limits=False), g.solve(T)
            for x in G:
                assert len(S) and _wrapped(S - x).max(axis=1).min() <= 1e-6, (size, q, x)
    assert routed >= 3


def test_near_family_folds_and_singular_wrists():
    """A Stanford arm calibrated by 1e-5 ... 1e-3: poses at the fold theta2 near 0 or pi (the wrist
    centre near the cylinder of radius d2 about axis 1: solutions in close pairs, or none, where the
    family's closed form has a double root) get the homotopy oracle's count; poses with theta5 near
    0 or pi (theta4 moved far from the family's) their generating q. (The oracle's paths are not
    trusted at a nearly singular wrist: there it finds fewer than the verified rows. Both at once
    is not covered: there solutions are still missed.)"""
    import homotopy_oracle as oracle

    t = robots.dh_table("stanford_arm")
    rng = np.random.default_rng(515)
    for size in (1e-5, 1e-4, 1e-3):
        for _ in range(2):
            p = lambda x: x + size * rng.normal(size=6)  # noqa: E731
            chain = sk.Chain.from_dh(p(t.a), p(t.alpha), p(t.d), p(t.theta_offset), t.joint_types)
            reach = _reach(chain)
            for k in range(10):
                q = rng.uniform(-np.pi, np.pi, 6)
                q[2] = rng.uniform(0.3, 0.8)
                q[[1, 4]] = rng.choice([-1, 1], 2) * rng.uniform(0.3, np.pi - 0.3, 2)  # (not both at once)
                fold = k < 5
                if fold:
                    q[1] = rng.choice([0.0, np.pi]) + rng.uniform(-3, 3) * size ** 0.5 * (k != 0)
                else:
                    q[4] = rng.choice([0.0, np.pi]) + rng.uniform(-3, 3) * size * (k != 5)
                T = chain.fk(q)
                S = ik.solve(chain, T, limits=False)
                _check_pose(chain, q, S, reach)
                if fold:
                    assert len(S) == oracle.count_for_grouping(chain, T, [0, 1, 2, 3, 4, 5], np.random.default_rng(k)), q


def test_issue_calibrated_puma_case():
    """The issue's pose: PUMA DH plus 1e-4 N(0, 1) from default_rng(9005), no solution before."""
    t = robots.dh_table("puma560")
    rng = np.random.default_rng(9005)
    p = lambda x: x + 1e-4 * rng.normal(size=6)  # noqa: E731
    chain = sk.Chain.from_dh(p(t.a), p(t.alpha), p(t.d), p(t.theta_offset), t.joint_types)
    q = np.array([1.78373, 1.07724, -1.54130, 2.41543, -0.36773, 1.74541])
    _check_pose(chain, q, ik.solve(chain, chain.fk(q), limits=False), _reach(chain))


def test_solution_counts_equal_the_homotopy_oracle():
    """The number of real solutions equals an independent count on a subset: the reduced equations
    of the grouping in use, built in homotopy_oracle.py from the chain's screws, solved by homotopy
    continuation (48 paths; the chart turned by pi/2 where a tangent is huge). The six commercial
    arms x 6 poses, 24 random special-geometry arms x 2 and the calibrated bases at four sizes x 2;
    both ik.solve (limits off) and the elimination's distinct (theta3, theta4, theta5) must match."""
    from concurrent.futures import ThreadPoolExecutor

    import homotopy_oracle as oracle

    rng = np.random.default_rng(77)
    chains = [(arm(n), 6) for n in ARMS]
    for k in range(0, 144, 6):
        a, alpha, d, _ = _special_arm(rng, k)
        chains.append((sk.Chain.from_dh(a, alpha, d, rng.uniform(-np.pi, np.pi, 6)), 2))
    for name in CALIBRATED_BASES:
        for size in (1e-8, 1e-6, 1e-3, 1e-1):
            chains.append((_calibrated(name, size, rng), 2))
    cases = []
    for chain, n in chains:
        try:
            g = ik.General6R(chain)
        except ValueError:
            assert _degenerate(chain, rng)
            continue
        for q in rng.uniform(-np.pi, np.pi, (n, 6)):
            cases.append((chain, g, chain.fk(q), int(rng.integers(1 << 30))))

    def one(case):
        chain, g, T, seed = case
        r = g.roles
        mine = oracle.angles(g.solve(T)[:, [r[2], r[3], r[4]]])
        return oracle.count_for_grouping(chain, T, r, np.random.default_rng(seed)), len(mine), len(
            ik.solve(chain, T, limits=False))

    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(one, cases))
    bad = [(i, r) for i, r in enumerate(results) if not r[0] == r[1] == r[2]]
    assert not bad, bad[:5]
    counts = [r[0] for r in results]
    assert len(counts) >= 100 and max(counts) >= 12 and min(counts) <= 4  # not a vacuous agreement


def test_automatic_method_agrees_with_both():
    """method='auto' picks the eigenvalues where the determinant cannot resolve most roots (a PUMA
    calibrated by 1e-6: the grouping kept is close to one that is degenerate on the nominal arm,
    det M is nearly flat), the determinant on a generic arm; on both the three methods give the same
    solution sets, each with its generating q."""
    rng = np.random.default_rng(41)
    cases = [(_calibrated("puma560", 1e-6, rng), "eigenvalues"), (robots.general_6r(), "determinant")]
    for chain, expected in cases:
        auto = ik.General6R(chain)
        assert auto.method == expected
        others = [ik.General6R(chain, method=m, eliminate=auto.roles[5]) for m in ("determinant", "eigenvalues")]
        reach = _reach(chain)
        for q in rng.uniform(-np.pi, np.pi, (40, 6)):
            S = auto.solve(chain.fk(q))
            _check_pose(chain, q, S, reach)
            for g in others:
                R = g.solve(chain.fk(q))
                assert len(R) == len(S) and all(_wrapped(R - s).max(axis=1).min() <= 1e-7 for s in S), g.method


@pytest.mark.parametrize("name", ("puma560", "ur5", "kuka_kr16", "abb_irb140"))
def test_elimination_agrees_with_the_closed_form(name):
    """Arms with a closed-form family have some regular grouping too: the elimination is then an
    independent check of the closed form."""
    chain = robots.get(name)
    g = ik.General6R(chain)
    rng = np.random.default_rng(3)
    for q in rng.uniform(-np.pi, np.pi, (60, 6)):
        T = chain.fk(q)
        A, B = g.solve(T), ik.solve(chain, T, limits=False)
        assert len(A) == len(B), q
        for s in A:
            assert _wrapped(B - s).max(axis=1).min() <= 1e-6


# ---- singular configurations with joint limits on: a solution inside the limits exists => one is returned

FAMILY_ARMS = [n for n in robots.names() if ik.classify(robots.get(n)).family != "none"]
# (the wrist of each lines up axes 4 and 6 at theta5 = -offset or pi - offset, inside joint 5's limits)


def _wrist_singular_q5(name, chain):
    """The joint-5 values inside the limits where axes 4 and 6 line up exactly: -offset or
    pi - offset of the DH table's theta5 (checked on the space Jacobian)."""
    off = robots.dh_table(name).theta_offset[4]
    out = []
    for t in (-off, np.pi - off):
        t = np.angle(np.exp(1j * t))
        q = np.zeros(6)
        q[4] = t
        J = chain.jacobian_space(q)
        if np.linalg.norm(np.cross(J[:3, 3], J[:3, 5])) < 1e-12 and chain.lower[4] <= t <= chain.upper[4]:
            out.append(t)
    return out


def _inside(chain, S):
    return np.all(S >= chain.lower - 1e-12) and np.all(S <= chain.upper + 1e-12)


def _check_free_intervals(chain, T, S, flags, why, reach):
    """Each wrist-singular row's reported theta4 interval holds the row, and the row moved to
    either end along its self-motion (theta4 + delta, theta6 -/+ delta) still reproduces T with
    every joint inside the limits (found in review: the interval was computed modulo 2 pi)."""
    j = 3 if 3 in why.free_intervals else 2
    k = 5 if j == 3 else 0  # the joint that moves with it (the reversed-chain family: joints 2, 0)
    for s, f, (lo, hi) in zip(S, flags, why.free_intervals[j]):
        if not f & 1:
            assert np.isnan(lo) and np.isnan(hi)
            continue
        assert lo <= s[j] + 1e-9 and s[j] <= hi + 1e-9
        for end in (lo, hi):
            if not np.isfinite(end):
                continue
            for sign in (1.0, -1.0):  # theta6 moves by -sigma delta; the pose tells which sign
                m = s.copy()
                m[j], m[k] = end, s[k] - sign * (end - s[j])
                if _pose_error(chain, m, T, reach) <= 1e-9:
                    assert _inside(chain, m[None]), (s, m, lo, hi)
                    break
            else:
                raise AssertionError(f"the row moved to its interval's end {end} leaves the pose: {s}")


@pytest.mark.parametrize("name", FAMILY_ARMS)
def test_wrist_singular_under_limits(name):
    """theta5 where axes 4 and 6 align (0 or pi from the wrist's zero): with the arm's limits on,
    q (inside them) generates the pose, so a row must come back: inside the limits, verified,
    flagged, with theta4 + theta6 (or the difference) of q's branch; also with q_ref far away."""
    chain = robots.get(name)
    reach = _reach(chain)
    rng = np.random.default_rng(55)
    singular = _wrist_singular_q5(name, chain)
    assert singular, name
    lo = np.where(np.isfinite(chain.lower), chain.lower, -np.pi)
    hi = np.where(np.isfinite(chain.upper), chain.upper, np.pi)
    for k in range(60):
        q = rng.uniform(lo, hi)
        q[4] = singular[k % len(singular)]
        T = chain.fk(q)
        for q_ref in (None, q, rng.uniform(lo, hi), np.full(6, 1e10)):
            S, flags, why = ik.solve(chain, T, q_ref=q_ref, return_flags=True, explain=True)
            assert len(S), (name, q, q_ref, why)
            assert _inside(chain, S)
            for s in S:
                assert _pose_error(chain, s, T, reach) <= 2e-10, (name, q, s)
            # q's branch: joints 1, 2, 3, 5 of q, theta4 and theta6 along the self-motion (with axes 2, 3,
            # 4 and 6 parallel, a UR arm's planar joints 2, 3, 4 and 6 all move along it)
            fixed = [0, 4] if ik.classify(chain).family == "three_parallel" else [0, 1, 2, 4]
            assert _wrapped(S[:, fixed] - q[fixed]).max(axis=1).min() <= 1e-6, (name, q, q_ref, S)
            _check_free_intervals(chain, T, S, flags, why, reach)
        S, flags, why = ik.solve(chain, T, return_flags=True, explain=True, all_copies=True, max_solutions=64)
        _check_free_intervals(chain, T, S, flags, why, reach)


POSITION_SINGULAR_ARMS = ("kuka_kr16", "abb_irb140")


def _centre_on_axis1(chain, q, rng):
    """q with joint 2 moved so that the wrist centre lies on axis 1 (brentq on its signed distance
    in the arm's plane), or None."""
    from scipy.optimize import brentq

    def signed(q2):
        qq = q.copy()
        qq[1] = q2
        J = chain.jacobian_space(qq)
        w4, v4, w5, v5 = J[:3, 3], J[3:, 3], J[:3, 4], J[3:, 4]
        n = np.cross(w4, w5)
        p4, p5 = np.cross(w4, v4), np.cross(w5, v5)   # points of the axes (|w| = 1)
        # the meeting point of axes 4 and 5 (the wrist centre)
        A = np.array([w4, -w5]).T
        t = np.linalg.lstsq(A, p5 - p4, rcond=None)[0]
        c = p4 + t[0] * w4
        w1, v1 = J[:3, 0], J[3:, 0]
        p1 = np.cross(w1, v1)
        d = (c - p1) - ((c - p1) @ w1) * w1
        e = np.cross(w1, [0.0, 0.0, 1.0]) if abs(w1[2]) < 0.9 else np.cross(w1, [1.0, 0.0, 0.0])
        x = np.array([np.cos(q[0]), np.sin(q[0]), 0.0])
        return d @ x if abs(w1 @ [0, 0, 1]) > 0.9 else d @ e

    grid = np.linspace(chain.lower[1], chain.upper[1], 200)
    vals = [signed(g) for g in grid]
    roots = [brentq(signed, a, b, xtol=1e-15) for a, b, fa, fb in zip(grid, grid[1:], vals, vals[1:]) if fa * fb < 0]
    if not roots:
        return None
    out = q.copy()
    out[1] = roots[rng.integers(len(roots))]
    return out


def _check_q1_intervals(chain, T, S, flags, why):
    """Each position-singular row's q1 interval (the wrist centre on axis 1) holds its q1, lies in
    joint 1's limits, and is right: asked for q1 just inside an end (q_ref), the solver keeps it; just
    outside an end that is not joint 1's limit, the row's branch (theta2, theta3 and the sign of
    theta5 stay along the self-motion) has no row with that q1."""
    for s, f, (lo, hi) in zip(S, flags, why.free_intervals[0]):
        if not f & 2:
            assert np.isnan(lo) and np.isnan(hi)
            continue
        assert chain.lower[0] - 1e-12 <= lo <= s[0] + 1e-9 and s[0] - 1e-9 <= hi <= chain.upper[0] + 1e-12, (s, lo, hi)
        for end, inward in ((lo, 1.0), (hi, -1.0)):
            for step, kept in ((1e-4 * inward, True), (-2e-3 * inward, False)):
                q1 = end + step
                if not kept and not chain.lower[0] + 1e-3 < q1 < chain.upper[0] - 1e-3:
                    continue
                ref = s.copy()
                ref[0] = q1
                R, fl = ik.solve(chain, T, q_ref=ref, return_flags=True)
                same = (np.abs(R[:, 0] - q1) <= 1e-7) & (fl & 2 > 0)
                if kept:
                    assert same.any(), (s, lo, hi, end)
                elif not f & 1:
                    branch = same & np.all(np.abs(R[:, 1:3] - s[1:3]) <= 1e-6, axis=1) & (np.sign(R[:, 4]) == np.sign(s[4]))
                    assert not branch.any(), (s, lo, hi, end)


@pytest.mark.parametrize("name", POSITION_SINGULAR_ARMS)
def test_wrist_centre_on_axis_1_under_limits(name):
    """The wrist centre on axis 1 (q1 free), also together with theta5 at its singular value: a
    row inside the limits is returned (q1 moved off q_ref's / 0 when that puts a joint outside)."""
    chain = robots.get(name)
    reach = _reach(chain)
    rng = np.random.default_rng(77)
    singular5 = _wrist_singular_q5(name, chain)
    done = both = 0
    for k in range(200):
        q = rng.uniform(chain.lower, chain.upper)
        if k % 3 == 0:
            q[4] = singular5[0]
        q = _centre_on_axis1(chain, q, rng)
        if q is None or not np.all((q >= chain.lower) & (q <= chain.upper)):
            continue
        T = chain.fk(q)
        for q_ref in (None, q, rng.uniform(chain.lower, chain.upper)):  # q: theta5 singular too, at q's q1
            S, flags, why = ik.solve(chain, T, q_ref=q_ref, return_flags=True, explain=True)
            assert len(S), (name, q.tolist(), q_ref)
            assert _inside(chain, S) and np.any(flags & 2)
            for s in S:
                assert _pose_error(chain, s, T, reach) <= 2e-10
            if done < 10:
                _check_q1_intervals(chain, T, S, flags, why)
        S, flags, why = ik.solve(chain, T, limits=False, return_flags=True, explain=True)
        assert np.all(np.isinf(why.free_intervals[0][flags & 2 > 0]))
        both += k % 3 == 0
        done += 1
    assert done >= 30 and both >= 10


def test_both_singular_with_joint1_limited():
    """The wrist centre on axis 1 and theta5 singular at q_ref's q1 (found in review: re-solving the
    branch at other q1 gave one row more, the merged wrist flips apart, and the branch was never
    matched): with joint 1 limited to [0.2, 1.0] a row inside the limits is returned, and each
    position-singular row has a finite q1 interval inside joint 1's limits."""
    base = robots.get("kuka_kr16")
    rng = np.random.default_rng(1)
    lower, upper = base.lower.copy(), base.upper.copy()
    lower[0], upper[0] = 0.2, 1.0
    chain = sk.Chain.from_screws(base.screws_home, base.fk(np.zeros(6)), "RRRRRR", lower=lower, upper=upper)
    checked = 0
    for _ in range(40):
        q = rng.uniform(lower, upper)
        q[4] = _wrist_singular_q5("kuka_kr16", base)[0]
        q = _centre_on_axis1(chain, q, rng)
        if q is None or not np.all((q >= lower) & (q <= upper)):
            continue
        T = chain.fk(q)
        for q_ref in (q, q + np.r_[1.5, np.zeros(5)]):  # q1 inside, and outside joint 1's limits
            S, flags, why = ik.solve(chain, T, q_ref=q_ref, return_flags=True, explain=True)
            assert len(S) and _inside(chain, S), (q, q_ref, why)
            lo, hi = why.free_intervals[0][flags & 2 > 0].T
            assert np.all(np.isfinite(lo)) and np.all(lo >= 0.2 - 1e-12) and np.all(hi <= 1.0 + 1e-12)
        checked += 1
    assert checked >= 10


def test_issue_singular_examples():
    c = robots.get("stanford_arm")
    q = np.array([0.4890695358459909, -2.3475437432423525, 0.7318215172848277, -0.6536143353835429, 0.0,
                  -2.444068905153734])
    assert len(ik.solve(c, c.fk(q))) >= 1
    c = robots.get("abb_irb140")
    q = np.array([-1.9218393168762489, -0.0021318000799873697, -1.7518787411314434, -2.8697706061220085,
                  1.9346419642276236, 0.9968706395133022])
    S = ik.solve(c, c.fk(q))
    assert len(S) >= 1 and _inside(c, S)
    c = robots.get("ur5")
    q = np.array([-2.488289261036474, -4.7888859868347495, -5.192472053875274, 3.685698033719037, np.pi,
                  -5.575155040074383])
    T = c.fk(q)
    for s in ik.solve(c, T, limits=False):
        assert _pose_error(c, s, T, _reach(c)) <= 2e-10


# ---- the contract as a property: random arms, poses, limits and q_ref

from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402

PROPERTY_ARMS = [robots.get(n) for n in ("puma560", "ur5", "kuka_kr16", "abb_irb140", "general_6r", "stanford_arm")] + \
    [arm(n) for n in ARMS] + [_prismatic_arm(np.random.default_rng(7))] + \
    [_calibrated(n, size, np.random.default_rng(11)) for n, size in (("puma560", 1e-5), ("stanford_arm", 1e-3))]


@settings(max_examples=300, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(k=st.integers(0, len(PROPERTY_ARMS) - 1), seed=st.integers(0, 2**32 - 1), limits=st.booleans(),
       ref=st.sampled_from(["none", "random", "huge", "q"]), copies=st.booleans())
def test_solve_contract_property(k, seed, limits, ref, copies):
    """Soundness (every row reproduces the pose, inside the limits when they are on) and
    completeness (the generating q, modulo 2 pi, when it is inside the limits and not singular)."""
    chain = PROPERTY_ARMS[k]
    rng = np.random.default_rng(seed)
    q = _sample_q(chain, rng, 1)[0]
    T = chain.fk(q)
    q_ref = {"none": None, "random": rng.uniform(-7, 7, 6), "huge": np.full(6, 1e10) * rng.choice([-1, 1], 6),
             "q": q}[ref]
    S = ik.solve(chain, T, q_ref=q_ref, limits=limits, all_copies=copies)
    reach = _reach(chain)
    for s in S:
        assert _pose_error(chain, s, T, reach) <= 2e-10
    if limits:
        assert _inside(chain, S)
    if np.linalg.svd(chain.jacobian_space(q))[1][-1] > 1e-6:
        assert len(S) and _wrapped(S - q).max(axis=1).min() <= 1e-6
    B, idx = ik.solve_batch(chain, T[None], limits=limits, all_copies=copies)
    assert len(B) == len(S)


def test_batch_cap_with_threads():
    """max_solutions in solve_batch on several threads (found in review: poses capped in the first
    pass and others overflowing made the retry too small): the first rows of solve() per pose."""
    c = robots.get("puma560")
    solver = ik.Solver(c)
    Ts = c.fk_batch(np.random.default_rng(0).uniform(-3, 3, (400, 6)))
    for cap in (1, 2, 3):
        for threads in (1, 2, 0):
            S, idx = ik.solve_batch(c, Ts, num_threads=threads, max_solutions=cap)
            for i in range(0, 400, 7):
                ref = solver.solve(Ts[i], None, True, False, cap)[0]
                assert np.array_equal(S[idx == i], ref) and len(ref) <= cap
    ur = robots.get("ur5")  # every copy (64 per branch), capped
    Tu = ur.fk_batch(np.random.default_rng(1).uniform(-3, 3, (50, 6)))
    S, idx = ik.solve_batch(ur, Tu, num_threads=2, all_copies=True, max_solutions=5)
    assert np.all(np.bincount(idx, minlength=50) == 5)


def test_solve_batch_with_threads_that_cannot_start(tmp_path):
    """A process whose address space cannot hold another thread's stack: solve_batch runs the
    poses on the threads it has (here the calling one) and gives the same rows."""
    import subprocess
    import sys
    script = tmp_path / "limited.py"
    script.write_text(
        "import resource, numpy as np\n"
        "from screwkit import ik, robots\n"
        "c = robots.get('puma560')\n"
        "Ts = c.fk_batch(np.random.default_rng(1).uniform(-3, 3, (50, 6)))\n"
        "ref, ri = ik.solve_batch(c, Ts, num_threads=1)\n"
        "used = int(open('/proc/self/statm').read().split()[0]) * resource.getpagesize()\n"
        "resource.setrlimit(resource.RLIMIT_AS, (used + (4 << 20), resource.RLIM_INFINITY))\n"
        "S, idx = ik.solve_batch(c, Ts, num_threads=64)\n"
        "assert np.array_equal(idx, ri) and np.array_equal(S, ref), 'different rows'\n"
        "print('ok')\n")
    res = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0 and res.stdout.strip() == "ok", res.stderr[-2000:]


@pytest.mark.parametrize("name", ("puma560", "kinova_gen3_lite", "calibrated_ur5", "stanford_calibrated"))
def test_adversarial_options_and_poses(name):
    """Bad option values are refused by name; poses beyond any reach (1e3 … 1e300 m away) and
    limits 1e-300 wide give documented empty results (an 'unreachable' or 'outside_limits'
    diagnosis), never NaN rows or a crash; huge q_ref entries change the order only."""
    rng = np.random.default_rng(99)
    t = robots.dh_table("stanford_arm")
    chain = {"puma560": lambda: robots.get("puma560"), "kinova_gen3_lite": lambda: arm("kinova_gen3_lite"),
             "calibrated_ur5": lambda: _calibrated("ur5", 1e-4, rng),
             "stanford_calibrated": lambda: sk.Chain.from_dh(*(x + 0.02 * rng.normal(size=6) for x in
                                                             (t.a, t.alpha, t.d, t.theta_offset)), t.joint_types)}[name]()
    q = _sample_q(chain, rng, 1)[0]
    T = chain.fk(q)
    for bad in (0, -1, 2.5, np.nan, np.inf, "3", [2]):
        with pytest.raises(ValueError, match="max_solutions"):
            ik.solve(chain, T, max_solutions=bad)
        with pytest.raises(ValueError, match="max_solutions"):
            ik.solve_batch(chain, T[None], max_solutions=bad)
    for far in (1e3, 1e155, 1e300):
        Tf = T.copy()
        Tf[:3, 3] = far * np.array([0.6, -0.8, 0.0])
        S, why = ik.solve(chain, Tf, explain=True)
        assert S.shape == (0, 6) and why.status == "unreachable", (far, why)
        S, idx = ik.solve_batch(chain, np.stack([Tf, T, Tf]), num_threads=2, limits=False)
        assert np.all(idx == 1) and np.all(np.isfinite(S)) and len(S)
    # limits 1e-300 wide around q: the generating q itself (to rounding) is the only point inside
    lower, upper = q - 1e-300, q + 1e-300
    tight = sk.Chain.from_screws(chain.screws_home, chain.fk(np.zeros(6)), chain.joint_types, lower=lower, upper=upper)
    S, why = ik.solve(tight, T, explain=True)
    assert np.all(np.isfinite(S))
    assert (len(S) and np.all(S >= lower - 1e-12) and np.all(S <= upper + 1e-12)) or why.status == "outside_limits"
    S = ik.solve(chain, T, q_ref=np.full(6, 1e10), limits=False)
    R = ik.solve(chain, T, limits=False)
    assert len(S) == len(R) and all(_wrapped(R - s).max(axis=1).min() <= 1e-9 for s in S)


def test_diagnosis_names_the_blocking_joints():
    """explain=True on a pose whose every solution has some joint outside the limits: status
    'outside_limits', and blocking counts, per joint, the unlimited solutions with no 2 pi copy of
    that joint inside its limits (counted here independently); a reachable pose inside them is
    'solved', an unreachable one 'unreachable'."""
    rng = np.random.default_rng(123)
    base = robots.get("puma560")
    lower, upper = np.full(6, -0.6), np.full(6, 0.6)
    chain = sk.Chain.from_screws(base.screws_home, base.fk(np.zeros(6)), "RRRRRR", lower=lower, upper=upper)
    seen = 0
    for _ in range(40):
        q = rng.uniform(-np.pi, np.pi, 6)
        T = chain.fk(q)
        S, why = ik.solve(chain, T, explain=True)
        unlimited = ik.solve(chain, T, limits=False)
        k = np.arange(-3, 4)[:, None, None]
        inside = np.any((unlimited[None] + 2 * np.pi * k >= lower - 1e-12) & (unlimited[None] + 2 * np.pi * k <= upper + 1e-12), axis=0)
        if len(S):
            assert why.status == "solved"
            continue
        assert why.status == "outside_limits" and len(unlimited)
        expected = {j: int(c) for j, c in enumerate((~inside).sum(axis=0)) if c}
        assert why.blocking == expected, (why.blocking, expected)
        seen += 1
    assert seen >= 20
    Tf = chain.fk(np.zeros(6))
    Tf[:3, 3] = [5.0, 0.0, 0.0]
    assert ik.solve(chain, Tf, explain=True)[1].status == "unreachable"
