"""Closed-form inverse kinematics (screwkit.ik) against independent checks (issue 3, "Tests").

Everything the solver returns is checked with numbers computed here, never with outputs of the code
under test: poses come from ``chain.fk``/``fk_batch`` of random joint vectors (forward kinematics is
itself checked against numpy DH products in test_chain.py / test_robots.py), the solutions are fed
back through ``fk_batch``, and the Aydın–Kucuk arms are compared with the paper's own joint formulas,
implemented below in numpy from the target's quaternion [w a b c] and position p.

Conventions of the checks
* reach: ``sum |a| + sum |d|`` of the DH table, plus the largest |limit| of every prismatic joint
  (its travel) and the lengths of the base and tool translations.  Every point an arm can reach is
  within this distance of its base, so "position error <= 1e-10 x reach" is the issue's
  "1e-10 in units of the arm's reach".
* rotation error: the angle of R_sol^T R_T, computed as 2 asin(|R_sol - R_T|_F / sqrt 8), which is
  exact for rotations and, unlike acos of the trace, accurate near zero.
* joint-space agreement ("q is among the solutions"): revolute angles modulo 2 pi, prismatic
  exactly, to JOINT_TOL.  A solution that reproduces the pose to 1e-10 lies within ~1e-10 x the
  condition number of the configuration from q; 1e-7 leaves room for the poorly conditioned random
  configurations among 10,000 while still telling apart any two genuinely different branches.
* solution counts ("at most 8 distinct solutions") use ``limits=False``, where every revolute angle
  is in (-pi, pi]; the ``limits=True`` output is checked against the ``limits=False`` one by counting
  2 pi copies inside the limits independently (``check_limit_copies``).

Sizes: each catalogue robot and each of the 200 random Pieper arms (25 of each of the 8 positioning
structures RRR ... PPP) gets 10,000 random q (the full spec: it fits the ~60 s budget on 2 cores);
the ``limits=True`` / 2 pi copy checks run on the first 500 poses of every arm, the
solve()-vs-solve_batch() comparison on the first 40.
"""

import numpy as np
import pytest

from screwkit import Chain, ik, robots

from reference import AK_DIMENSIONS, dh_frames

TWO_PI = 2 * np.pi
DEG = np.pi / 180
POS_TOL = 1e-10      # x reach
ROT_TOL = 1e-10      # rad
JOINT_TOL = 1e-7     # rad / m, see the module docstring
SING_TOL = 1e-6      # joint-space agreement at double roots (error ~ sqrt(eps) there)
N_POSES = 10_000
N_LIMITS = 500       # poses per arm for the limits=True checks
N_SINGLE = 40        # poses per arm for solve() vs solve_batch()

CLOSED_FORM_FAMILY = {  # from the arms' geometry (issue 3; test_robots.py checks the geometry)
    "puma560": "spherical_wrist",
    "stanford_arm": "spherical_wrist",
    "ur5": "three_parallel",
    "ur10": "three_parallel",
    "kuka_kr16": "spherical_wrist",
    "abb_irb140": "spherical_wrist",
    "aydin_kucuk_rrp_scara": "spherical_wrist",
    "aydin_kucuk_rrp_spherical": "spherical_wrist",
    "aydin_kucuk_rrr": "spherical_wrist",
}
STRUCTURES = ["RRR", "RRP", "RPR", "PRR", "RPP", "PRP", "PPR", "PPP"]

STATS = {}  # name -> worst errors seen, printed at the end of the module (pytest -s)


@pytest.fixture(scope="module", autouse=True)
def _report():
    yield
    if STATS:
        print("\nworst errors: position/reach, rotation [rad], |q - nearest solution|")
        for name, (pe, re, qe) in sorted(STATS.items()):
            print(f"  {name:40s} {pe:9.2e} {re:9.2e} {qe:9.2e}")


def _stat(name, pe, re, qe):
    old = STATS.get(name, (0.0, 0.0, 0.0))
    STATS[name] = (max(old[0], pe), max(old[1], re), max(old[2], qe))


# ---------------------------------------------------------------------------------------------
# independent helpers
# ---------------------------------------------------------------------------------------------

def wrap(x):
    """Angles into (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(x, float), TWO_PI)


def revolute_mask(chain):
    return np.array([t == "R" for t in chain.joint_types])


def joint_diff(a, b, rev):
    """a - b with revolute components modulo 2 pi (in (-pi, pi])."""
    d = np.asarray(a, float) - np.asarray(b, float)
    return np.where(rev, wrap(d), d)


def reach_of(dh, lower, upper):
    """sum |a| + sum |d| + prismatic travel + |base translation| + |tool translation| (see top)."""
    r = np.abs(dh.a).sum() + np.abs(dh.d).sum()
    for i, t in enumerate(dh.joint_types):
        if t == "P":
            r += max(abs(lower[i]), abs(upper[i]))
    for extra in (dh.base, dh.tool):
        if extra is not None:
            r += np.linalg.norm(np.asarray(extra)[:3, 3])
    return r


def catalogue_reach(name):
    chain = robots.get(name)
    return reach_of(robots.dh_table(name), chain.lower, chain.upper)


def random_q(chain, rng, n):
    return rng.uniform(chain.lower, chain.upper, (n, chain.dof))


def pose_errors(chain, S, T):
    """Position and rotation errors of fk(S[i]) against T[i]."""
    F = chain.fk_batch(S)
    pe = np.linalg.norm(F[:, :3, 3] - T[:, :3, 3], axis=1)
    fro = np.linalg.norm(F[:, :3, :3] - T[:, :3, :3], axis=(1, 2))
    re = 2 * np.arcsin(np.minimum(fro / np.sqrt(8), 1.0))
    return pe, re


def padded(S, idx, m):
    """Rows S grouped by pose index into (m, k, n) with NaN padding, a mask and each row's slot."""
    idx = np.asarray(idx, np.int64)
    counts = np.bincount(idx, minlength=m)
    k = max(int(counts.max()) if len(idx) else 0, 1)
    order = np.argsort(idx, kind="stable")
    starts = np.r_[0, np.cumsum(counts)[:-1]]
    slot = np.empty(len(idx), np.int64)
    slot[order] = np.arange(len(idx)) - starts[idx[order]]
    P = np.full((m, k, S.shape[1]), np.nan)
    P[idx, slot] = S
    mask = np.zeros((m, k), bool)
    mask[idx, slot] = True
    return P, mask, slot


def min_pairwise(P, mask, rev, modulo=True):
    """Per pose, the smallest max-norm distance between two different rows (inf if < 2 rows)."""
    d = P[:, :, None, :] - P[:, None, :, :]
    if modulo:
        d = np.where(rev, wrap(d), d)
    D = np.abs(d).max(axis=3)
    k = P.shape[1]
    bad = ~(mask[:, :, None] & mask[:, None, :]) | np.eye(k, dtype=bool)[None]
    D[bad] = np.inf
    return D.min(axis=(1, 2))


def nearest_distance(S, idx, Q, rev, m, modulo=True):
    """For each pose i, min over its solution rows of max_j |S - Q[i]| (revolute mod 2 pi)."""
    d = S - Q[idx]
    if modulo:
        d = np.where(rev, wrap(d), d)
    per_row = np.abs(d).max(axis=1)
    best = np.full(m, np.inf)
    np.minimum.at(best, idx, per_row)
    return best


def same_sets(Pa, ma, Pb, mb, rev, tol):
    """Per pose: equal row counts and every row of each set within tol of a row of the other."""
    ok = ma.sum(1) == mb.sum(1)
    d = np.abs(np.where(rev, wrap(Pa[:, :, None, :] - Pb[:, None, :, :]), Pa[:, :, None, :] - Pb[:, None, :, :]))
    D = d.max(axis=3)
    D[~(ma[:, :, None] & mb[:, None, :])] = np.inf
    a_to_b = np.where(ma, D.min(axis=2), 0.0)
    b_to_a = np.where(mb, D.min(axis=1), 0.0)
    tol = np.broadcast_to(np.asarray(tol, float), ok.shape)[:, None]
    ok &= (a_to_b <= tol).all(1) & (b_to_a <= tol).all(1)
    return ok, max(a_to_b.max(), b_to_a.max())


def copies_inside(S, lower, upper, rev):
    """Number of 2 pi copies s + 2 pi k of every joint value inside [lower, upper] (prismatic: 0/1),
    and their product per row: the number of limits=True rows a limits=False row must give."""
    with np.errstate(invalid="ignore"):
        n_rev = np.floor((upper - S) / TWO_PI) - np.ceil((lower - S) / TWO_PI) + 1
    n_pri = ((S >= lower) & (S <= upper)).astype(float)
    n = np.where(rev, np.maximum(n_rev, 0), n_pri)
    return n.prod(axis=1).astype(np.int64)


def check_limit_copies(chain, Pb, mb, S_lim, idx_lim, tol=1e-9):
    """limits=True rows (S_lim, idx_lim) against a base set (Pb, mb) of solutions modulo 2 pi:
    every row is inside [lower, upper] and a 2 pi copy of a base row, no row repeats, and every base
    row comes with exactly as many copies as there are inside the limits (counted here)."""
    lo, hi, rev = chain.lower, chain.upper, revolute_mask(chain)
    assert np.all(S_lim >= lo) and np.all(S_lim <= hi), "a limits=True solution is outside the limits"
    m, k, n = Pb.shape
    D = np.abs(np.where(rev, wrap(S_lim[:, None, :] - Pb[idx_lim]), S_lim[:, None, :] - Pb[idx_lim])).max(2)
    D[~mb[idx_lim]] = np.inf
    which = np.argmin(D, axis=1) if len(idx_lim) else np.zeros(0, np.int64)
    dist = D[np.arange(len(idx_lim)), which]
    assert np.all(dist <= tol), f"a limits=True row is no 2 pi copy of any solution (off by {dist.max():.2e})"
    base = Pb[idx_lim, which]
    shift = np.where(rev, np.round((S_lim - base) / TWO_PI), 0.0)
    assert np.all(np.abs(S_lim - base - TWO_PI * shift).max(axis=1, initial=0) <= tol)
    key = idx_lim * k + which
    # distinct (base row, shift) pairs: no duplicated copy
    keys = np.column_stack([key, shift.astype(np.int64)])
    assert len(np.unique(keys, axis=0)) == len(keys), "a 2 pi copy is returned twice"
    got = np.bincount(key, minlength=m * k).reshape(m, k)
    expected = np.zeros((m, k), np.int64)
    expected[mb] = copies_inside(Pb[mb], lo, hi, rev)
    bad = np.argwhere(got != expected)
    assert len(bad) == 0, (f"{len(bad)} solutions with a wrong number of 2 pi copies, e.g. pose {bad[0][0]}: "
                           f"{Pb[tuple(bad[0])]} has {got[tuple(bad[0])]}, expected {expected[tuple(bad[0])]}")


def sigma_min(chain, q, reach):
    """Smallest singular value of the space Jacobian at q, made dimensionless (translations and
    prismatic joints in units of the reach)."""
    J = np.array(chain.jacobian_space(q), float)
    J[3:] /= reach
    J[:, ~revolute_mask(chain)] *= reach
    return np.linalg.svd(J, compute_uv=False)[-1]


def assert_q_recovered(name, chain, reach, Q, best):
    """q is among the solutions: the nearest one within JOINT_TOL; or, for the rare ill-conditioned
    q (at most 1 in 1,000), within what the pose tolerance allows there, 1e-10 / sigma_min(J(q))
    (capped at 1e-4): near a fold of the position map two branches merge and the solver may return
    the double root once, and any joint vector that close reproduces the pose to ~1e-10."""
    loose = np.nonzero(best > JOINT_TOL)[0]
    assert len(loose) <= max(2, len(Q) // 1000), \
        f"{name}: {len(loose)} of {len(Q)} q not recovered to {JOINT_TOL} (worst {best.max():.2e}, q = {Q[np.argmax(best)]})"
    for i in loose:
        s = sigma_min(chain, Q[i], reach)
        assert best[i] <= min(1e-4, POS_TOL / s), \
            f"{name}: q = {Q[i]} is not among its solutions (off by {best[i]:.2e}; sigma_min(J) = {s:.2e})"


# ---------------------------------------------------------------------------------------------
# the full check of one arm on random joint vectors (tests 1, 2 and 5)
# ---------------------------------------------------------------------------------------------

def check_arm(name, chain, reach, rng, n_poses, stat_key=None):
    rev = revolute_mask(chain)
    solver = ik.Solver(chain)
    Q = random_q(chain, rng, n_poses)
    T = chain.fk_batch(Q)

    # limits=False: every revolute angle in (-pi, pi]
    S, idx = solver.solve_batch(T, 0, False)
    assert S.shape == (len(idx), 6) and idx.shape == (len(idx),)
    counts = np.bincount(idx, minlength=n_poses)
    assert counts.min() >= 1, f"{name}: pose {np.argmin(counts)} (q = {Q[np.argmin(counts)]}) has no solution"
    assert counts.max() <= 8, f"{name}: {counts.max()} solutions for one pose"
    assert counts.max() <= solver.max_solutions(False) <= 8
    assert np.all(np.abs(S[:, rev]) <= np.pi + 1e-12)
    pe, re = pose_errors(chain, S, T[idx])
    assert pe.max() <= POS_TOL * reach, f"{name}: position error {pe.max() / reach:.2e} x reach"
    assert re.max() <= ROT_TOL, f"{name}: rotation error {re.max():.2e} rad"
    best = nearest_distance(S, idx, Q, rev, n_poses)
    assert_q_recovered(name, chain, reach, Q, best)
    P, mask, _ = padded(S, idx, n_poses)
    sep = min_pairwise(P, mask, rev)
    assert sep.min() > 1e-9, f"{name}: two solutions of pose {np.argmin(sep)} coincide"
    _stat(stat_key or name, pe.max() / reach, re.max(), best.max())

    # limits=True on a subset: inside the limits, FK-verified, q itself present, all 2 pi copies
    m = min(N_LIMITS, n_poses)
    S_l, idx_l = solver.solve_batch(T[:m], 0, True, True)
    counts_l = np.bincount(idx_l, minlength=m)
    assert counts_l.max() <= solver.max_solutions(True)
    pe, re = pose_errors(chain, S_l, T[idx_l])
    assert pe.max() <= POS_TOL * reach and re.max() <= ROT_TOL
    best_l = nearest_distance(S_l, idx_l, Q[:m], rev, m, modulo=False)
    assert np.all(best_l <= np.maximum(best[:m], JOINT_TOL) + 1e-12), \
        f"{name}: q inside the limits is missing from the limits=True solutions"
    check_limit_copies(chain, P[:m], mask[:m], S_l, idx_l)

    # solve() per pose equals solve_batch(), with one thread and with all
    k = min(N_SINGLE, n_poses)
    S1, idx1 = solver.solve_batch(T[:k], 1, False)
    assert np.array_equal(idx1, idx[idx < k]) and np.allclose(S1, S[idx < k], rtol=0, atol=1e-14)
    for limits, (Sb, ib) in ((False, (S, idx)), (True, (S_l, idx_l))):
        for i in range(k):
            sols, flags = solver.solve(T[i], None, limits, True)
            assert flags.shape == (len(sols),) and flags.dtype == np.uint8
            mine = Sb[ib == i]
            ok, err = same_sets(sols[None], np.ones((1, len(sols)), bool), mine[None],
                                np.ones((1, len(mine)), bool), rev, 1e-12)
            assert ok[0], f"{name}: solve() and solve_batch() differ for pose {i} (limits={limits})"
    mod = ik.solve(chain, T[0], limits=False)
    assert np.allclose(mod, S[idx == 0], atol=1e-14)


def test_classify_catalogue():
    for name in robots.names():
        c = ik.classify(robots.get(name))
        assert c.family == CLOSED_FORM_FAMILY.get(name, "none"), name
        assert isinstance(c.name, str) and c.name and isinstance(c.detail, str) and c.detail


@pytest.mark.parametrize("name", sorted(CLOSED_FORM_FAMILY))
def test_catalogue_random_poses(name):
    check_arm(name, robots.get(name), catalogue_reach(name), np.random.default_rng(100), N_POSES)


# ---------------------------------------------------------------------------------------------
# random Pieper-type arms: any positioning structure, spherical wrist (test 2)
# ---------------------------------------------------------------------------------------------

def _random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q * np.linalg.det(q)


def pieper_arm(seed, structure):
    """Standard DH: joints 1-3 of the given structure with random a in [0.05, 0.5], |alpha| in
    [0.3, pi - 0.3] (random sign), d in [-0.4, 0.4], random theta offsets (|offset| in [0.3, pi - 0.3]
    for prismatic joints, whose direction it fixes; else any); a spherical Euler wrist
    a4 = a5 = a6 = 0, alpha4 = +-pi/2, alpha5 = -+pi/2, d5 = 0, d4 in [0.1, 0.5], d6 in [0, 0.2].
    Odd seeds get a random base pose. Revolute limits are random in [-7, -2.5] x [2.5, 7] (so some
    joints have 2 pi copies), prismatic limits in [-0.5, -0.1] x [0.1, 0.5]. Returns the chain,
    its reach and its DH table."""
    rng = np.random.default_rng(seed)
    types = structure + "RRR"

    def twist():
        return rng.choice([-1.0, 1.0]) * rng.uniform(0.3, np.pi - 0.3)

    s = rng.choice([-1.0, 1.0])
    a = np.r_[rng.uniform(0.05, 0.5, 3), 0, 0, 0]
    alpha = np.r_[twist(), twist(), twist(), s * np.pi / 2, -s * np.pi / 2, 0]
    d = np.r_[rng.uniform(-0.4, 0.4, 3), rng.uniform(0.1, 0.5), 0, rng.uniform(0, 0.2)]
    theta = np.array([twist() if t == "P" else rng.uniform(-np.pi, np.pi) for t in types])
    lower = np.array([-rng.uniform(0.1, 0.5) if t == "P" else -rng.uniform(2.5, 7) for t in types])
    upper = np.array([rng.uniform(0.1, 0.5) if t == "P" else rng.uniform(2.5, 7) for t in types])
    base = None
    if seed % 2:
        base = np.eye(4)
        base[:3, :3], base[:3, 3] = _random_rotation(rng), rng.uniform(-0.3, 0.3, 3)
    chain = Chain.from_dh(a, alpha, d, theta, types, convention="standard", base=base, lower=lower, upper=upper,
                          name=f"pieper_{structure}_{seed}")
    dh = robots.DHTable(a, alpha, d, theta, types, "standard", base, None)
    return chain, reach_of(dh, lower, upper), dh


PIEPER_ARMS = [(STRUCTURES[i % 8], 1000 + i) for i in range(200)]


@pytest.mark.parametrize("block", range(8))
def test_pieper_random_arms(block):
    """200 random Pieper arms in 8 blocks of 25, every block covering all 8 structures; 10,000 random
    q each: the properties of check_arm (FK-verified, q recovered, <= 8 distinct, limits, copies)."""
    for j, (structure, seed) in enumerate(PIEPER_ARMS[25 * block: 25 * (block + 1)]):
        i = 25 * block + j
        chain, reach, _ = pieper_arm(seed, structure)
        assert ik.classify(chain).family == "spherical_wrist", (structure, seed, ik.classify(chain).detail)
        check_arm(f"pieper {structure} (seed {seed})", chain, reach, np.random.default_rng(seed), N_POSES,
                  f"pieper {structure} (25 arms)")


def oblique_wrist_arm(seed, structure):
    """As pieper_arm, but an oblique spherical wrist: a4 = a5 = d5 = 0 (axes 4, 5, 6 meet at the
    origin of DH frame 4) with |alpha4|, |alpha5| in [0.4, pi/2 - 0.2] or [pi/2 + 0.2, pi - 0.4], so
    axis 5 is not perpendicular to axes 4 and 6 (solved by subproblems 2 and 1, not Euler angles)."""
    chain, _, dh = pieper_arm(seed, structure)
    rng = np.random.default_rng(seed + 7)

    def oblique():
        x = rng.uniform(0.4, np.pi / 2 - 0.2) if rng.random() < 0.5 else rng.uniform(np.pi / 2 + 0.2, np.pi - 0.4)
        return rng.choice([-1.0, 1.0]) * x

    alpha = dh.alpha.copy()
    alpha[3], alpha[4] = oblique(), oblique()
    dh = dh._replace(alpha=alpha)
    chain = Chain.from_dh(dh.a, dh.alpha, dh.d, dh.theta_offset, dh.joint_types, convention="standard",
                          base=dh.base, lower=chain.lower, upper=chain.upper)
    return chain, reach_of(dh, chain.lower, chain.upper), dh


@pytest.mark.parametrize("structure", STRUCTURES)
def test_oblique_wrist_arms(structure):
    """Two oblique-wrist arms per positioning structure, 2,000 random q each: the properties of
    check_arm; classified as a spherical wrist, named oblique."""
    for seed in (3000 + STRUCTURES.index(structure), 3100 + STRUCTURES.index(structure)):
        chain, reach, _ = oblique_wrist_arm(seed, structure)
        c = ik.classify(chain)
        assert c.family == "spherical_wrist" and c.name.startswith("oblique"), c.name
        check_arm(f"oblique wrist {structure} (seed {seed})", chain, reach, np.random.default_rng(seed), 2000)


def reversed_arm(chain):
    """The chain from the tool to the base, built here from screws (numpy only): joints 6 ... 1 with
    screws -Ad(M^-1) S_i and home M^-1, so that fk_rev(q[::-1]) = fk(q)^-1. A UR arm becomes one with
    axes 3, 4, 5 parallel and axes 1, 2 intersecting; a PUMA one with its spherical wrist at the base."""
    Minv = np.linalg.inv(chain.home)
    R, p = Minv[:3, :3], Minv[:3, 3]
    screws = []
    for S in chain.screws_home[::-1]:
        w, v = R @ S[:3], R @ S[3:]
        screws.append(-np.r_[w, v + np.cross(p, w)])
    return Chain.from_screws(np.array(screws), Minv, chain.joint_types[::-1],
                             lower=chain.lower[::-1], upper=chain.upper[::-1])


@pytest.mark.parametrize("name", ["ur5", "puma560", "kuka_kr16", "aydin_kucuk_rrp_scara"])
def test_reversed_arms(name):
    """An arm whose family shows only from the tool side (UR with axes 3-4-5 parallel, a wrist at the
    base) is solved through its reversed chain; the properties of check_arm on 5,000 random q."""
    source = robots.get(name)
    chain = reversed_arm(source)
    q = np.random.default_rng(1).uniform(-1, 1, 6)
    np.testing.assert_allclose(chain.fk(q[::-1]) @ source.fk(q), np.eye(4), atol=1e-12)
    c = ik.classify(chain)
    assert c.reversed and c.family == ik.classify(source).family, c.name
    check_arm(f"reversed {name}", chain, catalogue_reach(name), np.random.default_rng(7), 5000)


# ---------------------------------------------------------------------------------------------
# three parallel axes (2, 3, 4) with axes 5 and 6 not intersecting: (q1, q5) from a quartic
# ---------------------------------------------------------------------------------------------

def three_parallel_arm(seed, a5=None):
    """Standard DH, 6R: alpha2, alpha3 in {0, pi} (axes 2, 3, 4 parallel, possibly antiparallel),
    alpha1, alpha4, alpha5 random with |alpha| in [0.3, pi - 0.3], every a in [0.05, 0.5] (a5 != 0:
    axes 5 and 6 do not meet; or the given a5), d in [-0.4, 0.4], random theta offsets. Odd seeds get
    a random base pose and a tool offset; limits random in [-7, -2.5] x [2.5, 7]."""
    rng = np.random.default_rng(seed)

    def twist():
        return rng.choice([-1.0, 1.0]) * rng.uniform(0.3, np.pi - 0.3)

    a = rng.uniform(0.05, 0.5, 6) * rng.choice([-1.0, 1.0], 6)
    if a5 is not None:
        a[4] = a5
    alpha = np.r_[twist(), rng.choice([0.0, np.pi]), rng.choice([0.0, np.pi]), twist(), twist(), twist()]
    d = rng.uniform(-0.4, 0.4, 6)
    theta = rng.uniform(-np.pi, np.pi, 6)
    lower, upper = -rng.uniform(2.5, 7, 6), rng.uniform(2.5, 7, 6)
    base = tool = None
    if seed % 2:
        base, tool = np.eye(4), np.eye(4)
        base[:3, :3], base[:3, 3] = _random_rotation(rng), rng.uniform(-0.3, 0.3, 3)
        tool[:3, :3], tool[:3, 3] = _random_rotation(rng), rng.uniform(-0.1, 0.1, 3)
    chain = Chain.from_dh(a, alpha, d, theta, "RRRRRR", convention="standard", base=base, tool=tool,
                          lower=lower, upper=upper, name=f"three_parallel_{seed}")
    dh = robots.DHTable(a, alpha, d, theta, "RRRRRR", "standard", base, tool)
    return chain, reach_of(dh, lower, upper), dh


THREE_PARALLEL_SEEDS = range(2000, 2040)


@pytest.mark.parametrize("block", range(4))
def test_three_parallel_random_arms(block):
    """40 random arms with axes 2, 3, 4 parallel and axes 5, 6 skew, 2,000 random q each (every
    fourth one reversed: axes 3, 4, 5 parallel): the properties of check_arm."""
    for seed in THREE_PARALLEL_SEEDS[10 * block: 10 * (block + 1)]:
        chain, reach, _ = three_parallel_arm(seed)
        if seed % 4 == 3:
            chain = reversed_arm(chain)
        c = ik.classify(chain)
        assert c.family == "three_parallel" and "intersect" not in c.name, (seed, c.name)
        assert c.reversed == (seed % 4 == 3)
        check_arm(f"three parallel (seed {seed})", chain, reach, np.random.default_rng(seed), 2000,
                  "three parallel, skew 5-6 (40 arms)")


def newton_solutions(chain, T, rng, starts):
    """Solutions of fk(q) = T found by Newton's method on the space twist error from random
    starts (numpy, the chain's Jacobian only): an independent lower bound on the solution set."""
    found = []
    for _ in range(starts):
        q = rng.uniform(-np.pi, np.pi, 6)
        for _ in range(60):
            F = chain.fk(q)
            R = T[:3, :3] @ F[:3, :3].T
            w = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
            dp = T[:3, 3] - F[:3, 3]
            if max(np.linalg.norm(w), np.linalg.norm(dp)) < 1e-13:
                found.append(wrap(q))
                break
            V = np.r_[w, dp - np.cross(w, F[:3, 3])]
            step = np.linalg.lstsq(chain.jacobian_space(q), V, rcond=None)[0]
            q = q + step * min(1.0, 0.5 / max(np.abs(step).max(), 1e-300))
    return found


def test_three_parallel_complete_against_newton():
    """Every solution that multi-start Newton finds is among the closed-form ones (no branch is
    missed), for arms whose poses have 6 or 8 solutions."""
    rng = np.random.default_rng(5)
    checked = 0
    for seed in list(THREE_PARALLEL_SEEDS)[:8]:
        chain, reach, _ = three_parallel_arm(seed)
        solver = ik.Solver(chain)
        for _ in range(3):
            T = chain.fk(rng.uniform(-np.pi, np.pi, 6))
            sols, _ = solver.solve(T, None, False)
            for qn in newton_solutions(chain, T, rng, 150):
                assert np.abs(wrap(sols - qn)).max(1).min() < 1e-8, \
                    f"seed {seed}: Newton found {qn}, not among the {len(sols)} closed-form solutions"
                checked += 1
    assert checked > 100


def test_three_parallel_nearly_wrist_singular():
    """Skew axes 5, 6 with axes 4 and 6 able to align (alpha5 = -alpha4): poses within 1e-9 .. 1e-3
    rad of the wrist singularity, where the quartic's roots pair up and are re-solved by bisection.
    Every pose has FK-verified solutions, and q is among them up to the pose's conditioning
    (1e-10 / sigma_min(J)) for all but a few near folds (there two solutions nearly coincide and
    the linear bound underestimates how far a valid one may lie)."""
    missed, total = 0, 0
    for seed in (3000, 3001, 3002, 3003):
        chain0, reach, dh = three_parallel_arm(seed)
        alpha = dh.alpha.copy()
        alpha[4] = -alpha[3]
        dh = dh._replace(alpha=alpha)
        chain = Chain.from_dh(dh.a, dh.alpha, dh.d, dh.theta_offset, dh.joint_types, convention="standard",
                              base=dh.base, tool=dh.tool)
        solver = ik.Solver(chain)
        rng = np.random.default_rng(seed)
        for _ in range(400):
            q = rng.uniform(-3, 3, 6)
            q[4] = wrap(-dh.theta_offset[4] + 10 ** rng.uniform(-9, -3) * rng.choice([-1.0, 1.0]))
            T = chain.fk(q)
            sols, _ = solver.solve(T, None, False)
            assert len(sols) >= 1, (seed, q)
            assert_valid(chain, reach, sols, T)
            total += 1
            missed += np.abs(wrap(sols - q)).max(1).min() >= 1e-6 + POS_TOL / sigma_min(chain, q, reach)
    assert missed <= total // 200, f"q not recovered for {missed} of {total} nearly singular poses"


@pytest.mark.parametrize("a5", [1e-3, 1e-6, 3e-8, 2e-9, 1e-10])
def test_three_parallel_nearly_intersecting(a5):
    """Axes 5 and 6 almost meeting, above the 1e-9 classification tolerance (reach ~ 3 m) or within
    it (2e-9, 1e-10: classified as meeting): every solution is still found and FK-verified."""
    chain, reach, _ = three_parallel_arm(2100, a5=a5)
    assert ("intersect" in ik.classify(chain).name) == (a5 / reach < 1e-9)
    check_arm(f"three parallel, a5 = {a5}", chain, reach, np.random.default_rng(3), 2000)


@pytest.mark.parametrize("name,param,eps", [(n, p, e) for n in ("puma560", "ur5") for p in ("a4", "alpha2", "alpha4")
                                             for e in (1e-11, 3e-10)])
def test_geometry_within_the_tolerance(name, param, eps):
    """An arm only within the 1e-9 classification tolerance of its family (a wrist offset, axes 2-3
    or 4-5 off by eps): still classified so, and its solutions are exact for the actual geometry
    (FK-verified to 1e-10, q recovered), not for the idealised one."""
    dh = robots.dh_table(name)
    a, alpha = dh.a.copy(), dh.alpha.copy()
    {"a4": a, "alpha2": alpha, "alpha4": alpha}[param][1 if param == "alpha2" else 3] += eps
    chain = Chain.from_dh(a, alpha, dh.d, dh.theta_offset, dh.joint_types, convention=dh.convention,
                          base=dh.base, tool=dh.tool)
    assert ik.classify(chain).family == CLOSED_FORM_FAMILY[name]
    check_arm(f"{name}, {param} + {eps}", chain, catalogue_reach(name), np.random.default_rng(3), 1000)


# ---------------------------------------------------------------------------------------------
# the three Aydın–Kucuk arms against the paper's joint formulas (test 3)
# ---------------------------------------------------------------------------------------------
#
# Y. Aydın and S. Kucuk, "Quaternion based inverse kinematics for industrial robot manipulators with
# Euler wrist", IEEE ICM 2006 (text in /work/shared/papers, letters missing).  The end pose is the
# pair ([w <a b c>], <px py pz>) (eq. 14).  The wrist centre is the end point (Q4..Q6 carry no
# translation), so p alone gives joints 1-3; the wrist angles come from the quaternion N4 of
# M4 = Q4 Q5 Q6, obtained as N_{i+1} = Q_i^{-1} N_i from N1 = [w a b c].  Angles are full angles;
# inside the quaternions c_i, s_i are cos, sin of theta_i / 2 (the paper's notation).

def quat_from_rot(R):
    """[w, a, b, c] of rotation matrices R (m, 3, 3) (Shepperd: the largest of the four squares)."""
    t = np.trace(R, axis1=1, axis2=2)
    r = lambda i, j: R[:, i, j]
    cands = [np.stack([1 + t, r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)], 1),
             np.stack([r(2, 1) - r(1, 2), 1 + 2 * r(0, 0) - t, r(0, 1) + r(1, 0), r(0, 2) + r(2, 0)], 1),
             np.stack([r(0, 2) - r(2, 0), r(0, 1) + r(1, 0), 1 + 2 * r(1, 1) - t, r(1, 2) + r(2, 1)], 1),
             np.stack([r(1, 0) - r(0, 1), r(0, 2) + r(2, 0), r(1, 2) + r(2, 1), 1 + 2 * r(2, 2) - t], 1)]
    k = np.argmax(np.stack([t, r(0, 0), r(1, 1), r(2, 2)], 1), axis=1)
    q = np.choose(k[:, None], cands)
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def inv_z(theta, n):
    """Q^{-1} N for Q = ([c s k], 0), a rotation theta about z: the paper's
    [w c + c s, a c + b s, b c - a s, c c - w s] pattern (eqs. 36, 61, 81)."""
    c, s = np.cos(theta / 2), np.sin(theta / 2)
    n1, n2, n3, n4 = n
    return np.array([n1 * c + n4 * s, n2 * c + n3 * s, n3 * c - n2 * s, n4 * c - n1 * s])


def inv_y(theta, n):
    """Q^{-1} N for a rotation theta about y (eqs. 61, 81: N41 = N31 c + N33 s, N42 = N32 c - N34 s,
    N43 = N33 c - N31 s, N44 = N34 c + N32 s; the signs, lost in the text, re-derived)."""
    c, s = np.cos(theta / 2), np.sin(theta / 2)
    n1, n2, n3, n4 = n
    return np.array([n1 * c + n3 * s, n2 * c - n4 * s, n3 * c - n1 * s, n4 * c + n2 * s])


def paper_wrist(n):
    """Eqs. 42-44 (60-62, 79-81): M4 = Q4 Q5 Q6 = [c5 c(4+6), s5 s(6-4), s5 c(4-6), c5 s(4+6)]
    (half angles; the signs re-derived from Rz Ry Rz) equated to N4 = [n1 n2 n3 n4]:
    theta5 = 2 atan2(+-sqrt(n2^2 + n3^2), sqrt(n1^2 + n4^2)),
    theta4 = atan2(n4, n1) + atan2(-+n2, +-n3), theta6 = atan2(n4, n1) - atan2(-+n2, +-n3)
    (the paper's 'arctan(N44/N41) +- arctan(N42/N43)' with the quadrant of the branch's sin(theta5/2)).
    Returns the two branches: arrays (2, 3, m)."""
    n1, n2, n3, n4 = n
    out = []
    for sign in (1.0, -1.0):
        t5 = 2 * np.arctan2(sign * np.hypot(n2, n3), np.hypot(n1, n4))
        sum_half, diff_half = np.arctan2(n4, n1), np.arctan2(-sign * n2, sign * n3)
        out.append([sum_half + diff_half, t5, sum_half - diff_half])
    return np.array(out)


def solve_sc(a, b, c):
    """The appendix: a sin(theta) + b cos(theta) = c -> theta = atan2(a, b) -+ atan2(sqrt(a^2 + b^2 - c^2), c)
    (both signs; rows 0 and 1), with a validity mask."""
    disc = a * a + b * b - c * c
    r = np.sqrt(np.maximum(disc, 0))
    base = np.arctan2(a, b)
    return np.array([base - np.arctan2(r, c), base + np.arctan2(r, c)]), disc >= 0


def paper_scara(T, h, l1, l2):
    """Example A (eqs. 24-44).  Position (eq. 34/36): px = l1 c1 + l2 c12, py = l1 s1 + l2 s12,
    pz = h - d3.  Eq. 39: theta2 = atan2(+-sqrt(1 - A^2), A), A = (px^2 + py^2 - l1^2 - l2^2)/(2 l1 l2);
    eq. 40: theta1 = atan2(py, px) - atan2(l2 s2, l1 + l2 c2) (the garbled '+-' of eq. 40 is the
    elbow's sign, carried here by s2); eq. 41: d3 = h - pz.  Wrist: N2 = Q1^-1 N, N3 = Q2^-1 N2,
    N4 = N3 (Q3 is a pure translation)."""
    px, py, pz = T[:, 0, 3], T[:, 1, 3], T[:, 2, 3]
    n = quat_from_rot(T[:, :3, :3]).T
    A = (px ** 2 + py ** 2 - l1 ** 2 - l2 ** 2) / (2 * l1 * l2)
    sols, valid = [], []
    for sign in (1.0, -1.0):
        t2 = np.arctan2(sign * np.sqrt(np.maximum(1 - A * A, 0)), A)
        t1 = np.arctan2(py, px) - np.arctan2(l2 * np.sin(t2), l1 + l2 * np.cos(t2))
        d3 = h - pz
        n4 = inv_z(t2, inv_z(t1, n))
        for t4, t5, t6 in paper_wrist(n4):
            sols.append(np.stack([t1, t2, d3, t4, t5, t6], 1))
            valid.append(np.abs(A) <= 1)
    return np.stack(sols, 1), np.stack(valid, 1)


def paper_spherical(T, h, l1, l2):
    """Example B (eqs. 45-62).  Position: px = -l1 s1 + (l2 + d3) s2 c1, py = l1 c1 + (l2 + d3) s2 s1,
    pz = h + (l2 + d3) c2.  Eq. 57: -px s1 + py c1 = l1, solved by the appendix's a sin + b cos = c
    (a = -px, b = py, c = l1; both signs); eq. 58: d3 = sqrt((px c1 + py s1)^2 + (pz - h)^2) - l2
    (the paper's positive root: the boom points away from the shoulder); eq. 59:
    theta2 = atan2((px c1 + py s1)/(d3 + l2), (pz - h)/(d3 + l2)) (the garbled '+-' of eq. 59 is fixed
    by px c1 + py s1 = (d3 + l2) s2).  Wrist: N2 = Q1^-1 N, N3 = Q2^-1 N2 (about y), N4 = N3."""
    px, py, pz = T[:, 0, 3], T[:, 1, 3], T[:, 2, 3]
    n = quat_from_rot(T[:, :3, :3]).T
    t1s, ok = solve_sc(-px, py, np.full_like(px, l1))
    sols, valid = [], []
    for t1 in t1s:
        u = px * np.cos(t1) + py * np.sin(t1)
        d3 = np.hypot(u, pz - h) - l2
        t2 = np.arctan2(u / (d3 + l2), (pz - h) / (d3 + l2))
        n4 = inv_y(t2, inv_z(t1, n))
        for t4, t5, t6 in paper_wrist(n4):
            sols.append(np.stack([t1, t2, d3, t4, t5, t6], 1))
            valid.append(ok)
    return np.stack(sols, 1), np.stack(valid, 1)


def paper_rrr(T, h, l1, l2, l3):
    """Example C (eqs. 63-81).  Position: pz = h + l3 c3; px + i py = e^{i theta1}(l1 + L e^{i theta2})
    with L = l2 + l3 s3.  Eq. 76: theta3 = atan2(+-sqrt(1 - ((pz - h)/l3)^2), (pz - h)/l3); eq. 77:
    theta2 = atan2(+-sqrt(1 - B^2), B), B = (px^2 + py^2 - l1^2 - L^2)/(2 l1 L); eq. 78:
    theta1 = atan2(py, px) -+ atan2(sqrt(px^2 + py^2 - C^2), C), C = (px^2 + py^2 + l1^2 - L^2)/(2 l1)
    (the appendix form of px c1 + py s1 = l1 + L c2 = C), the sign being that of L s2 (derived: the
    angle from p to link 1 is atan2(L s2, l1 + L c2)).  Wrist: N2 = Q1^-1 N, N3 = Q2^-1 N2,
    N4 = Q3^-1 N3 (about y)."""
    px, py, pz = T[:, 0, 3], T[:, 1, 3], T[:, 2, 3]
    n = quat_from_rot(T[:, :3, :3]).T
    u = (pz - h) / l3
    sols, valid = [], []
    for s3 in (1.0, -1.0):
        t3 = np.arctan2(s3 * np.sqrt(np.maximum(1 - u * u, 0)), u)
        L = l2 + l3 * np.sin(t3)
        r2 = px ** 2 + py ** 2
        B = (r2 - l1 ** 2 - L ** 2) / (2 * l1 * L)
        C = (r2 + l1 ** 2 - L ** 2) / (2 * l1)
        for s2 in (1.0, -1.0):
            t2 = np.arctan2(s2 * np.sqrt(np.maximum(1 - B * B, 0)), B)
            t1 = np.arctan2(py, px) - np.sign(L * np.sin(t2)) * np.arctan2(np.sqrt(np.maximum(r2 - C * C, 0)), C)
            n4 = inv_y(t3, inv_z(t2, inv_z(t1, n)))
            for t4, t5, t6 in paper_wrist(n4):
                sols.append(np.stack([t1, t2, t3, t4, t5, t6], 1))
                valid.append((np.abs(u) <= 1) & (np.abs(B) <= 1))
    return np.stack(sols, 1), np.stack(valid, 1)


AK_CASES = [(name, {"aydin_kucuk_rrp_scara": paper_scara, "aydin_kucuk_rrp_spherical": paper_spherical,
                     "aydin_kucuk_rrr": paper_rrr}[name], dims) for name, dims in AK_DIMENSIONS]


@pytest.mark.parametrize("name,paper,dims", AK_CASES)
def test_aydin_kucuk_papers_formulas(name, paper, dims):
    """For 2,000 random targets (fk of random q inside the limits) the solver's solution set equals
    the set of the paper's formulas over all their branches, to 1e-9 (*): with limits=False (angles
    modulo 2 pi) and with limits=True (the paper's set, with every 2 pi copy inside the limits).
    For the spherical arm the paper takes the positive root of eq. 58 (boom pointing away from the
    shoulder, l2 + d3 > 0); the solver's limits=False set also holds the reflected boom
    l2 + d3 < 0, which is compared after removing it (and with limits=True it lies outside the
    stroke).

    (*) Where the solutions are ill-conditioned (e.g. the RRR arm's wrist centre near the circle
    l2 + l3 s3 = 0, where theta2 barely moves it) two exact formulas can differ by more: there the
    tolerance is 1e-12 / sigma_min(J) over the target's solutions, the joint change that moves the
    pose by 1e-12 (both the paper's formulas and the solver reproduce the pose to < 1e-12); fewer
    than 10% of the targets may need it (about 7% do on the RRR arm, sigma_min < 1e-3)."""
    chain = robots.get(name, **dims)
    rev = revolute_mask(chain)
    rng = np.random.default_rng(7)
    m = 2000
    Q = random_q(chain, rng, m)
    T = chain.fk_batch(Q)
    P, mask = paper(T, **dims)
    mask &= np.isfinite(P).all(axis=2)
    assert mask.any(axis=1).all()
    # the formulas themselves: all their branches reproduce the pose, and q is among them
    pe, re = pose_errors(chain, P[mask], T[np.nonzero(mask)[0]])
    assert pe.max() < 1e-12 and re.max() < 1e-12
    d = np.abs(joint_diff(P, Q[:, None, :], rev)).max(axis=2)
    d[~mask] = np.inf
    assert d.min(axis=1).max() < 1e-9

    # 1e-9, or for an ill-conditioned target what 1e-12 in the pose allows (see the docstring)
    reach = reach_of(robots.dh_table(name, **dims), chain.lower, chain.upper)
    sig = np.full(mask.shape, np.inf)
    for i, j in np.argwhere(mask):
        sig[i, j] = sigma_min(chain, P[i, j], reach)
    tol = np.maximum(1e-9, 1e-12 / sig.min(axis=1))
    assert np.mean(tol > 1e-9) < 0.1

    S, idx = ik.solve_batch(chain, T, limits=False)
    if name == "aydin_kucuk_rrp_spherical":
        keep = S[:, 2] + dims["l2"] > 0
        S, idx = S[keep], idx[keep]
    Ps, ms, _ = padded(S, idx, m)
    ok, err = same_sets(Ps, ms, P, mask, rev, tol)
    bad = np.nonzero(~ok)[0]
    assert len(bad) == 0, (f"{len(bad)} targets where ik.solve differs from the paper (max {err:.2e}), e.g. q = "
                           f"{Q[bad[0]]}: solver {Ps[bad[0]][ms[bad[0]]]}, paper {P[bad[0]][mask[bad[0]]]}")
    # limits=True: the paper's set wrapped into the limits with all 2 pi copies
    S_l, idx_l = ik.solve_batch(chain, T, limits=True, all_copies=True)
    check_limit_copies(chain, P, mask, S_l, idx_l, tol=tol[idx_l])
    _stat(f"{name} vs paper", 0.0, 0.0, err)


# ---------------------------------------------------------------------------------------------
# singular configurations (test 4): theta5 = 0, arm stretched, wrist centre on axis 1
# ---------------------------------------------------------------------------------------------

PIEPER_SINGULAR = ("RRR", 4244)   # a generic Pieper arm that can put its wrist centre on axis 1
SINGULAR_ARMS = ["puma560", "kuka_kr16", "ur5", "ur5_offset", "pieper"]
THREE_PARALLEL_ARMS = ("ur5", "ur5_offset")  # ur5_offset: a UR5 with axes 5 and 6 0.03 m apart


def singular_arm(name):
    """(chain, DH table, reach) of a catalogue arm, of the Pieper arm PIEPER_SINGULAR, or of the
    UR5 with a 0.03 m offset a5 between axes 5 and 6 (three parallel axes, no intersecting pair)."""
    if name == "pieper":
        chain, reach, dh = pieper_arm(PIEPER_SINGULAR[1], PIEPER_SINGULAR[0])
        return chain, dh, reach
    if name == "ur5_offset":
        dh = robots.dh_table("ur5")
        a = dh.a.copy()
        a[4] = 0.03
        dh = dh._replace(a=a)
        src = robots.get("ur5")
        chain = Chain.from_dh(dh.a, dh.alpha, dh.d, dh.theta_offset, dh.joint_types, convention=dh.convention,
                              lower=src.lower, upper=src.upper)
        return chain, dh, reach_of(dh, chain.lower, chain.upper)
    chain = robots.get(name)
    return chain, robots.dh_table(name), catalogue_reach(name)


def axes(dh, q):
    """Standard DH: joint i's axis (z_{i-1}, o_{i-1}) for i = 1..6 and the origin of frame 4, which is
    the wrist centre when a4 = a5 = d5 = 0 (independent numpy DH products)."""
    frames, _ = dh_frames(dh.a, dh.alpha, dh.d, dh.theta_offset, dh.joint_types, dh.convention, q, base=dh.base)
    base = np.eye(4) if dh.base is None else np.asarray(dh.base)
    poses = [base] + list(frames)
    return [(p[:3, 2], p[:3, 3]) for p in poses[:6]], frames[3][:3, 3], frames


def position_jacobian(dh, q, point):
    """d point / d(q1, q2, q3) for a point fixed to link 3."""
    ax, _, _ = axes(dh, q)
    cols = [z if t == "P" else np.cross(z, point - o) for (z, o), t in zip(ax[:3], dh.joint_types)]
    return np.array(cols).T


def assert_valid(chain, reach, sols, T):
    assert len(sols) >= 1
    pe, re = pose_errors(chain, sols, np.repeat(T[None], len(sols), 0))
    assert pe.max() <= POS_TOL * reach and re.max() <= ROT_TOL


def singular_q(chain, rng):
    """Random q inside the limits and inside (-pi, pi) (so limits=False returns it unwrapped)."""
    lo, hi = np.maximum(chain.lower, -np.pi + 0.1), np.minimum(chain.upper, np.pi - 0.1)
    return rng.uniform(lo, hi)


@pytest.mark.parametrize("name", SINGULAR_ARMS)
def test_wrist_singular(name):
    """theta5 = 0 (the DH angle: joint 5 at minus its offset): axes 4 and 6 aligned.  The pose is
    fk(q), so it has solutions; the wrist-singular branch of q is returned (spherical wrist: once,
    with joints 1-3 of q and theta4 + theta6 = q4 + q6), flagged 1, with theta4 = q_ref[3] (else 0),
    reproducing the pose; with q_ref = q, q itself is the first row."""
    chain, dh, reach = singular_arm(name)
    rev = revolute_mask(chain)
    solver = ik.Solver(chain)
    spherical = name not in THREE_PARALLEL_ARMS
    off5 = dh.theta_offset[4]
    rng = np.random.default_rng(11)
    for trial in range(20):
        q = singular_q(chain, rng)
        q[4] = wrap(-off5)
        T = chain.fk(q)
        q_other = singular_q(chain, rng)
        for q_ref, limits in [(None, False), (q_other, False), (q, False), (q_other, True)]:
            sols, flags = solver.solve(T, q_ref, limits)
            assert len(sols) >= 1, (f"{name}: no solution for the reachable pose fk(q), q = {q} (theta5 = 0), "
                                    f"q_ref = {q_ref}, limits = {limits}")
            assert_valid(chain, reach, sols, T)
            wrist = (flags & 1).astype(bool)
            assert np.all(np.abs(np.sin(sols[wrist, 4] + off5)) < 1e-9)
            branch = wrist & (np.abs(wrap(sols[:, 0] - q[0])) < SING_TOL)
            assert branch.any(), (f"{name}: the wrist-singular branch of q = {q} is missing (q_ref = {q_ref}, "
                                  f"limits = {limits}):\n{sols}\nflags {flags}")
            t4 = 0.0 if q_ref is None else q_ref[3]
            chosen = np.abs(wrap(sols[wrist, 3] - t4)) < 1e-12
            if spherical:
                assert np.all(chosen), "theta4 of a wrist-singular solution"
            else:
                # UR: theta4 = q_ref[3] (else 0) unless the planar joints 2, 3 cannot reach with it;
                # then the nearest reachable theta4, at the reach boundary of the planar 2R chain:
                # axes 2, 3 and 6 (now parallel to them) are collinear seen along axis 2
                for sol in sols[wrist][~chosen]:
                    S = chain.screws(sol)
                    pts = [np.cross(S[i, :3], S[i, 3:]) for i in range(6)]  # points on the axes
                    n = S[1, :3]
                    u, v = pts[2] - pts[1], pts[5] - pts[2]
                    u, v = u - (u @ n) * n, v - (v @ n) * n
                    assert abs(n @ np.cross(u, v)) <= 1e-6 * np.linalg.norm(u) * np.linalg.norm(v), \
                        "a theta4 other than q_ref[3] is only taken at the planar reach boundary"
            if not limits:
                P, mask, _ = padded(sols, np.zeros(len(sols), np.int64), 1)
                assert min_pairwise(P, mask, rev)[0] > 1e-9
            if spherical:
                # the branch of q: joints 1-3 as in q, theta4 + theta6 = q4 + q6, exactly one such row
                same = (np.abs(joint_diff(sols[:, :3], q[:3], rev[:3])).max(1) < SING_TOL) & wrist
                if not limits:
                    assert same.sum() == 1, f"{name}: the wrist-singular branch of q returned {same.sum()} times"
                assert same.any()
                assert np.all(np.abs(wrap(sols[same, 3] + sols[same, 5] - q[3] - q[5])) < SING_TOL)
            if q_ref is q:
                assert np.abs(joint_diff(sols, q, rev)).max(1).min() < SING_TOL
                assert np.linalg.norm(sols[0] - q) < SING_TOL, "with q_ref = q the first row should be q"


def stretched_q(dh, q, name):
    """q with joint 3 set so that the arm is stretched (elbow double root), computed from DH
    products: for arms with axes 2 and 3 parallel, the squared distance of the wrist centre (UR: of
    axis 4) from axis 2 is a + b cos q3 + c sin q3, largest at q3 = atan2(c, b).  For the generic
    Pieper arm, q3 where det d(wrist centre)/d(q1, q2, q3) changes sign (bisection): a fold of the
    position map, where two positioning solutions meet."""
    q = q.copy()
    if name != "pieper":
        def f(q3):
            qq = q.copy()
            qq[2] = q3
            ax, wc, frames = axes(dh, qq)
            x = frames[2][:3, 3] if name in THREE_PARALLEL_ARMS else wc
            z1, o1 = ax[1]
            v = x - o1
            v = v - (v @ z1) * z1
            return v @ v
        b, c = (f(0) - f(np.pi)) / 2, f(np.pi / 2) - (f(0) + f(np.pi)) / 2
        q[2] = np.arctan2(c, b)
        return q

    def det(q3):
        qq = q.copy()
        qq[2] = q3
        return np.linalg.det(position_jacobian(dh, qq, axes(dh, qq)[1]))
    grid = np.linspace(-np.pi, np.pi, 721)
    vals = np.array([det(t) for t in grid])
    k = np.nonzero(np.sign(vals[:-1]) != np.sign(vals[1:]))[0]
    if len(k) == 0:
        return None
    lo, hi = grid[k[0]], grid[k[0] + 1]
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if np.sign(det(mid)) == np.sign(det(lo)):
            lo = mid
        else:
            hi = mid
    q[2] = 0.5 * (lo + hi)
    return q


def stretched_cases(name, n):
    chain, dh, reach = singular_arm(name)
    rng = np.random.default_rng(12)
    out = []
    while len(out) < n:
        q = stretched_q(dh, singular_q(chain, rng), name)
        if q is not None and abs(np.sin(q[4] + dh.theta_offset[4])) > 0.2:
            out.append(q)
    return chain, reach, out


@pytest.mark.parametrize("name", SINGULAR_ARMS)
def test_arm_stretched(name):
    """Arm stretched (elbow double root): valid, FK-verified solutions, q among them, no two
    solutions within 1e-9 of each other (the brief's check of "the double root returned once")."""
    chain, reach, cases = stretched_cases(name, 10)
    rev = revolute_mask(chain)
    for q in cases:
        T = chain.fk(q)
        for limits in (False, True):
            sols = ik.solve(chain, T, limits=limits)
            assert_valid(chain, reach, sols, T)
            P, mask, _ = padded(sols, np.zeros(len(sols), np.int64), 1)
            assert min_pairwise(P, mask, rev, modulo=not limits)[0] > 1e-9
            assert np.abs(joint_diff(sols, q, rev)).max(1).min() < SING_TOL


@pytest.mark.parametrize("name", SINGULAR_ARMS)
def test_arm_stretched_double_root_once(name):
    """Stricter than the brief's 1e-9: at a pose made by fk at the exact stretched configuration, the
    elbow double root is only split by rounding (by ~sqrt(eps) ~ 1e-8 rad), so exactly one returned
    solution may lie within SING_TOL = 1e-6 of q.  For the PUMA (axes 1 and 2 meet: both shoulder
    branches are stretched) that leaves 2 shoulder x 1 elbow x 2 wrist = 4 solutions."""
    chain, reach, cases = stretched_cases(name, 10)
    rev = revolute_mask(chain)
    for q in cases:
        sols = ik.solve(chain, chain.fk(q), limits=False)
        near = np.abs(joint_diff(sols, q, rev)).max(1) < SING_TOL
        assert near.sum() == 1, (f"{name}: the double root at q = {q} is returned {near.sum()} times:\n"
                                 f"{sols[near]}")
        if name == "puma560":
            assert len(sols) == 4


def wrist_centre_on_axis1(dh, chain, rng, reach):
    """q with the wrist centre on joint 1's axis: Gauss-Newton on (q2, q3) for the component of the
    wrist centre perpendicular to axis 1 (from DH products), from random starts."""
    for _ in range(200):
        q = singular_q(chain, rng)
        for _ in range(50):
            ax, wc, _ = axes(dh, q)
            z0, o0 = ax[0]
            proj = np.eye(3) - np.outer(z0, z0)
            r = proj @ (wc - o0)
            if np.linalg.norm(r) < 1e-15 * reach:
                break
            J = proj @ position_jacobian(dh, q, wc)[:, 1:]
            q[1:3] -= np.linalg.lstsq(J, r, rcond=None)[0]
        if (np.linalg.norm(r) < 1e-14 * reach and np.all(np.abs(q[1:3]) < np.pi)
                and abs(np.sin(q[4] + dh.theta_offset[4])) > 0.2):
            return q
    raise AssertionError("no configuration with the wrist centre on axis 1 found")


@pytest.mark.parametrize("name", ["kuka_kr16", "pieper", "aydin_kucuk_rrr"])
def test_wrist_centre_on_first_axis(name):
    """Wrist centre on joint 1's axis (q1 free): every solution is flagged 2, has q1 = q_ref[0] (else
    0) and reproduces the pose; with q_ref = q, q itself is among them.  (The PUMA cannot do this:
    its shoulder offset d3 keeps the wrist centre off axis 1; nor can a UR arm, offset d4.)"""
    if name == "aydin_kucuk_rrr":
        chain, reach = robots.get(name), catalogue_reach(name)
        dh = None
    else:
        chain, dh, reach = singular_arm(name)
    rev = revolute_mask(chain)
    rng = np.random.default_rng(13)
    for trial in range(5):
        if dh is None:
            # AK RRR: px + i py = e^{i q1}(l1 + L e^{i q2}), L = l2 + l3 sin q3 (eqs. 63-65), zero for
            # L = l1 = 0.30, q2 = pi: sin q3 = (l1 - l2)/l3 = 1/6 (q2 = pi is outside the limits,
            # hence limits=False below)
            q = singular_q(chain, rng)
            q[1] = np.pi
            q[2] = np.arcsin((0.30 - 0.25) / 0.30) if trial % 2 else np.pi - np.arcsin((0.30 - 0.25) / 0.30)
        else:
            q = wrist_centre_on_axis1(dh, chain, rng, reach)
        T = chain.fk(q)
        q_other = singular_q(chain, rng)
        for q_ref in (None, q_other, q):
            sols, flags = ik.Solver(chain).solve(T, q_ref, False)
            assert_valid(chain, reach, sols, T)
            assert np.all(flags & 2), f"{name}: wrist centre on axis 1 not flagged: {flags}"
            q1 = 0.0 if q_ref is None else q_ref[0]
            assert np.all(np.abs(wrap(sols[:, 0] - q1)) < 1e-12)
            P, mask, _ = padded(sols, np.zeros(len(sols), np.int64), 1)
            assert min_pairwise(P, mask, rev)[0] > 1e-9
            if q_ref is q:
                assert np.abs(joint_diff(sols, q, rev)).max(1).min() < SING_TOL


# ---------------------------------------------------------------------------------------------
# joint limits, q_ref ordering, unreachable poses (test 5; the 2 pi copies are checked in check_arm)
# ---------------------------------------------------------------------------------------------

def some_arms():
    arms = [(n, robots.get(n), catalogue_reach(n)) for n in sorted(CLOSED_FORM_FAMILY)]
    for structure, seed in PIEPER_ARMS[:8]:
        chain, reach, _ = pieper_arm(seed, structure)
        arms.append((f"pieper {structure}", chain, reach))
    return arms


def test_ur5_every_copy_inside_limits():
    """UR5, limits +-2 pi: every revolute value has two copies in [-2 pi, 2 pi], so each of the
    limits=False solutions comes 2^6 = 64 times (counted, and compared copy by copy)."""
    chain = robots.get("ur5")
    assert np.allclose(chain.lower, -TWO_PI) and np.allclose(chain.upper, TWO_PI)
    rng = np.random.default_rng(14)
    m = 100
    T = chain.fk_batch(random_q(chain, rng, m))
    S, idx = ik.solve_batch(chain, T, limits=False)
    S_l, idx_l = ik.solve_batch(chain, T, limits=True, all_copies=True)
    assert np.array_equal(np.bincount(idx_l, minlength=m), 64 * np.bincount(idx, minlength=m))
    P, mask, _ = padded(S, idx, m)
    check_limit_copies(chain, P, mask, S_l, idx_l)


def test_batch_rows_packed_for_any_thread_count():
    """solve_batch packs the rows of each thread's poses and closes the gaps between threads; a
    thread that runs out of room (UR5 with +-2 pi limits: up to 512 rows for one pose) makes the
    batch be solved again. Every thread count gives the rows of solve() per pose, in pose order."""
    rng = np.random.default_rng(23)
    for chain, limits in ((robots.get("puma560"), False), (robots.get("ur5"), True)):
        solver = ik.Solver(chain)
        T = chain.fk_batch(random_q(chain, rng, 13))
        expected = [solver.solve(T[i], None, limits, True)[0] for i in range(len(T))]
        for m in (0, 1, 5, 13):
            for threads in (1, 2, 3, 7, 20):
                S, idx = solver.solve_batch(T[:m], threads, limits, True)
                assert S.shape == (len(idx), 6) and S.dtype == np.float64 and idx.dtype == np.intp
                assert np.array_equal(idx, np.repeat(np.arange(m), [len(e) for e in expected[:m]]))
                for i in range(m):
                    assert np.array_equal(S[idx == i], expected[i]), (m, threads, i)


def test_sorted_by_distance_to_q_ref():
    rng = np.random.default_rng(15)
    for name, chain, reach in some_arms():
        solver = ik.Solver(chain)
        for _ in range(20):
            T = chain.fk(random_q(chain, rng, 1)[0])
            q_ref = random_q(chain, rng, 1)[0]
            for limits in (False, True):
                sols, flags = solver.solve(T, q_ref, limits, True)
                unsorted = solver.solve(T, None, limits, True)[0]
                ok, _ = same_sets(sols[None], np.ones((1, len(sols)), bool), unsorted[None],
                                  np.ones((1, len(unsorted)), bool), np.zeros(6, bool), 1e-9)
                assert ok[0], f"{name}: q_ref changed the solution set"
                dist = np.linalg.norm(sols - q_ref, axis=1)
                assert np.all(np.diff(dist) >= -1e-12), f"{name}: rows not sorted by distance to q_ref"
                assert flags.shape == (len(sols),)


def test_unreachable_poses():
    rng = np.random.default_rng(16)
    for name, chain, reach in some_arms():
        solver = ik.Solver(chain)
        T_in = chain.fk(random_q(chain, rng, 1)[0])
        for scale in (1.5, 10.0, 1e6):
            T = T_in.copy()
            T[:3, :3] = _random_rotation(rng)
            direction = rng.normal(size=3)
            T[:3, 3] = scale * reach * direction / np.linalg.norm(direction)
            # with limits=False a prismatic joint is unbounded: only all-revolute arms are bounded then
            for limits in ((False, True) if "P" not in chain.joint_types else (True,)):
                sols, flags = solver.solve(T, None, limits)
                assert sols.shape == (0, 6) and flags.shape == (0,), name
                assert ik.solve(chain, T, limits=limits).shape == (0, 6)
            S, idx = solver.solve_batch(np.stack([T_in, T, T_in]), 0, True)
            assert set(idx.tolist()) == {0, 2} and np.sum(idx == 0) == np.sum(idx == 2) >= 1


def test_prismatic_stroke_limits():
    """AK SCARA: d3 = h - pz (eq. 41), stroke [0, 0.30]; a target 0.1 above the column top needs
    d3 = -0.1: solutions with limits=False (all with d3 = -0.1), none with limits=True."""
    chain = robots.get("aydin_kucuk_rrp_scara")
    q = np.array([0.3, 0.5, 0.1, 0.2, 0.4, 0.6])
    T = chain.fk(q)
    T[2, 3] = 0.40 + 0.1
    sols = ik.solve(chain, T, limits=False)
    assert len(sols) > 0 and np.allclose(sols[:, 2], -0.1, atol=1e-12)
    assert_valid(chain, catalogue_reach("aydin_kucuk_rrp_scara"), sols, T)
    assert ik.solve(chain, T, limits=True).shape == (0, 6)


# ---------------------------------------------------------------------------------------------
# bad input (test 6)
# ---------------------------------------------------------------------------------------------

def _raises(fn, *words):
    with pytest.raises(ValueError) as info:
        fn()
    msg = str(info.value).lower()
    assert any(w.lower() in msg for w in words), f"unhelpful message: {info.value}"
    return str(info.value)


def test_bad_input():
    chain = robots.get("puma560")
    solver = ik.Solver(chain)
    q = np.array([0.1, 0.2, -0.3, 0.4, 0.5, 0.6])
    T = chain.fk(q)
    rng = np.random.default_rng(17)
    for i, j in [(0, 3), (1, 1), (2, 0)]:
        for bad in (np.nan, np.inf):
            Tb = T.copy()
            Tb[i, j] = bad
            _raises(lambda: solver.solve(Tb), "nan", "finite")
            _raises(lambda: ik.solve(chain, Tb), "nan", "finite")
    for shape_bad in (T[:3], T.ravel(), T[None], T[:3, :3], np.zeros((4, 5))):
        msg = _raises(lambda: solver.solve(shape_bad), "shape")
        assert "(4, 4)" in msg or "4x4" in msg
    # rotation off orthonormal by more than the documented 1e-6 (R^T R - I ~ 2 eps)
    for eps in (1e-5, 1e-4, 1e-2):
        E = rng.normal(size=(3, 3))
        E = eps * (E + E.T) / np.abs(E + E.T).max()
        for Rb in (T[:3, :3] @ (np.eye(3) + E), T[:3, :3] * (1 + eps)):
            Tb = T.copy()
            Tb[:3, :3] = Rb
            _raises(lambda: solver.solve(Tb), "rotation", "orthonormal", "orthogonal")
    Tb = T.copy()
    Tb[:3, :3] = -Tb[:3, :3]       # orthogonal, det -1: a reflection
    _raises(lambda: solver.solve(Tb), "rotation", "det")
    # ... and accepted when off by 1e-8, still solved (q found to what 1e-8 in R allows)
    for Rb in (T[:3, :3] @ (np.eye(3) + 1e-8 * np.diag([1.0, -1, 0.5])), T[:3, :3] * (1 + 1e-8)):
        Tb = T.copy()
        Tb[:3, :3] = Rb
        for limits in (False, True):
            sols = solver.solve(Tb, None, limits)[0]
            assert len(sols) > 0
            assert np.abs(joint_diff(sols, q, revolute_mask(chain))).max(1).min() < 1e-6
    for i, v in [(0, 0.1), (3, 2.0), (1, -1e-3), (2, 1.0)]:
        Tb = T.copy()
        Tb[3, i] = v
        _raises(lambda: solver.solve(Tb), "last row", "rigid", "homogeneous")
    for bad_ref in (np.zeros(5), np.zeros(7), np.zeros((2, 3)), np.zeros(0)):
        _raises(lambda: solver.solve(T, bad_ref), "q_ref")
    _raises(lambda: ik.solve(chain, T, q_ref=np.full(6, np.nan)), "q_ref")
    # batches
    _raises(lambda: solver.solve_batch(T, 0, True), "shape")
    _raises(lambda: ik.solve_batch(chain, np.stack([T, T])[:, :3]), "shape")
    Tb = np.stack([T, T, T])
    Tb[1, 0, 0] = np.nan
    _raises(lambda: ik.solve_batch(chain, Tb), "nan", "finite")
    Tb = np.stack([T, T, T])
    Tb[2, :3, :3] *= 1.001
    msg = _raises(lambda: ik.solve_batch(chain, Tb), "rotation", "orthonormal")
    assert "2" in msg, f"the message should name the bad pose: {msg}"
    S, idx = ik.solve_batch(chain, np.zeros((0, 4, 4)))
    assert S.shape == (0, 6) and idx.shape == (0,)


def test_general_6r_has_no_closed_form_and_goes_to_the_elimination():
    """No closed-form family: ik.solve / solve_batch / Solver use the general 6R elimination (the
    same solutions as ik.general_6r, with joint limits applied); a chain with neither is refused
    with a message saying why: two prismatic joints and no closed-form family (one prismatic joint
    is the elimination's root: test_special_6r.test_prismatic_root_arms)."""
    chain = robots.get("general_6r")
    assert ik.classify(chain).family == "none"
    rng = np.random.default_rng(31)
    Q = random_q(chain, rng, 20)
    T = chain.fk_batch(Q)
    S, idx = ik.solve_batch(chain, T, limits=False)
    for i in range(len(T)):
        g = ik.general_6r(chain, T[i])
        ok, _ = same_sets(g[None], np.ones((1, len(g)), bool), S[idx == i][None], np.ones((1, np.sum(idx == i)), bool),
                          np.ones(6, bool), 1e-12)
        assert ok[0] and len(g) >= 1
        sols = ik.solve(chain, T[i])  # limits on
        assert np.all(sols >= chain.lower - 1e-12) and np.all(sols <= chain.upper + 1e-12)
    bad = Chain.from_dh([0.3, 0.2, 0.1, 0.1, 0.2, 0.1], [0.4, 0.9, 1.3, 0.7, 1.1, 0.5], [0.1, 0.2, 0.3, 0.1, 0.2, 0.3],
                        [0.0] * 6, "RPPRRR")
    assert ik.classify(bad).family == "none"
    with pytest.raises(ValueError) as info:
        ik.Solver(bad)
    msg = str(info.value).lower()
    assert "no closed-form family" in msg and "more than one prismatic" in msg and "general" in msg, msg


# ---------------------------------------------------------------------------------------------
# regressions found in review
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["ur5", "ur10", "ur5_offset"])
def test_ur_nearly_wrist_singular_poses_are_solved(name):
    """q5 within 1e-13 .. 1e-6 of the wrist singularity: solutions exist, reproduce the pose and
    contain q (the haversine form of the q5 equation keeps such tiny angles accurate) up to the
    problem's own conditioning: the smallest singular value of J is about |q5| times a link length,
    so joints computed to ~1e-13 are fixed by the pose only to about 1e-12 / |q5|. (ur5_offset, its
    axes 5 and 6 apart, is solved by the quartic instead.)"""
    chain, _, reach = singular_arm(name)
    solver = ik.Solver(chain)
    rng = np.random.default_rng(5)
    for _ in range(300):
        q = rng.uniform(-3, 3, 6)
        q[4] = 10 ** rng.uniform(-13, -6) * rng.choice([-1.0, 1.0])
        T = chain.fk(q)
        sols, _ = solver.solve(T, None, False)
        assert len(sols) >= 1, q
        assert_valid(chain, reach, sols, T)
        # below, the pose is singular to within the 1e-10 check and a representative is returned
        if name == "ur5_offset":
            # the quartic's roots there are polished by bisection (q5 snaps onto the singularity
            # within 1e-10); q is fixed by the pose only to about 1e-10 / sigma_min(J)
            tol = 1e-6 + POS_TOL / sigma_min(chain, q, reach) if abs(q[4]) > 1e-9 else np.inf
        else:  # the haversine form resolves q5 down to 1e-11
            tol = 1e-6 + 1e-12 / abs(q[4]) if abs(q[4]) > 1e-11 else np.inf
        assert np.abs(wrap(sols - q)).max(1).min() < tol, q


def test_half_infinite_and_wide_limits():
    """A revolute joint with one infinite bound gets the copy in the turn next to the finite bound;
    a range of k turns (k < 16) holds up to k + 1 copies of the angle."""
    dh = robots.dh_table("puma560")
    q = np.array([-3.5, 0.2, 0.3, 0.4, 0.5, 0.6])
    half = Chain.from_dh(dh.a, dh.alpha, dh.d, dh.theta_offset, dh.joint_types,
                         lower=[-np.inf] + [-np.pi] * 5, upper=[0.0] + [np.pi] * 5)
    sols = ik.solve(half, half.fk(q))
    assert len(sols) >= 1 and np.all(sols[:, 0] <= 0.0) and np.all(sols[:, 0] > -2 * np.pi)
    assert np.abs(sols - q).max(1).min() < 1e-9
    wide = Chain.from_dh(dh.a, dh.alpha, dh.d, dh.theta_offset, dh.joint_types,
                         lower=[-10 * np.pi] + [-np.pi] * 5, upper=[10 * np.pi] + [np.pi] * 5)
    base = ik.solve(wide, wide.fk(q), limits=False)
    sols = ik.solve(wide, wide.fk(q), all_copies=True)
    assert len(sols) == 10 * len(base)   # 10 copies of any angle inside a 10-turn range (none at a bound)
    assert np.all(np.abs(sols[:, 0]) <= 10 * np.pi)


def test_redundant_positioning_is_refused():
    """Three parallel revolute axes before a spherical wrist: a continuum of solutions, ValueError."""
    chain = Chain.from_dh([0.4, 0.3, 0.2, 0, 0, 0], [0, 0, np.pi / 2, np.pi / 2, -np.pi / 2, 0], [0, 0, 0, 0.2, 0, 0.1])
    with pytest.raises(ValueError, match="degenerate positioning"):
        ik.Solver(chain)


def test_pose_rotation_slightly_off_is_projected():
    """A rotation 1e-8 off orthonormal (accepted: tolerance 1e-6) is solved as the nearest rotation:
    the stretched-elbow KR 16 pose keeps its solutions."""
    chain = robots.get("kuka_kr16")
    q = np.array([0.3, -1.0, -0.0521914, 0.4, 0.9, 0.7])
    T = chain.fk(q)
    exact = ik.solve(chain, T, limits=False)
    T[0, 1] += 1e-8
    assert len(ik.solve(chain, T, limits=False)) == len(exact) >= 1
