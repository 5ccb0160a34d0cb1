"""Serial-chain kinematics against independent computations: DH matrix products, the PoE product
of lie.exp_se3, and finite differences of fk for every derivative."""

import numpy as np
import pytest

import screwkit as sk
from screwkit import lie, robots

from reference import dh_frames


def random_pose(rng):
    return lie.exp_se3(np.r_[rng.uniform(-2, 2, 3), rng.uniform(-0.5, 0.5, 3)])


def random_dh_chain(seed, convention, types):
    rng = np.random.default_rng(seed)
    n = len(types)
    p = dict(a=rng.uniform(-0.5, 0.5, n), alpha=rng.uniform(-np.pi, np.pi, n), d=rng.uniform(-0.5, 0.5, n),
             theta_offset=rng.uniform(-np.pi, np.pi, n))
    base, tool = random_pose(rng), random_pose(rng)
    chain = sk.Chain.from_dh(**p, joint_types=types, convention=convention, base=base, tool=tool)
    return chain, p, base, tool


def random_screw_chain(seed, types):
    rng = np.random.default_rng(seed)
    screws = []
    for t in types:
        w = rng.normal(size=3)
        w /= np.linalg.norm(w)
        if t == "R":
            screws.append(np.r_[w, -np.cross(w, rng.normal(size=3))])
        else:
            screws.append(np.r_[np.zeros(3), w])
    frames = np.array([random_pose(rng) for _ in types])
    return sk.Chain.from_screws(np.array(screws), random_pose(rng), types, link_frames=frames)


CHAINS = {
    "dh-standard-RRRRRR": random_dh_chain(1, "standard", "RRRRRR")[0],
    "dh-modified-RPRRPR": random_dh_chain(2, "modified", "RPRRPR")[0],
    "screws-RRPRRRR": random_screw_chain(3, "RRPRRRR"),
    "screws-P": random_screw_chain(4, "P"),
    **{name: robots.get(name) for name in robots.names()},
}


@pytest.fixture(params=sorted(CHAINS), scope="module")
def chain(request):
    return CHAINS[request.param]


def states(chain, seed=0, k=5):
    rng = np.random.default_rng(seed)
    for _ in range(k):
        n = chain.dof
        yield rng.uniform(-np.pi, np.pi, n), rng.uniform(-2, 2, n), rng.uniform(-3, 3, n)


def poe(chain, q):
    """exp(q1 S1) … exp(qn Sn) M by the Lie-group core: independent of Chain's own walker."""
    T = np.eye(4)
    for qi, S in zip(q, chain.screws_home):
        T = T @ lie.exp_se3(qi * S)
    return T


# --- forward kinematics --------------------------------------------------------------------------


@pytest.mark.parametrize("convention,types", [("standard", "RRRRRR"), ("standard", "RRPRRR"), ("modified", "RPRRPR")])
def test_from_dh_matches_dh_matrix_product(convention, types):
    chain, p, base, tool = random_dh_chain(7, convention, types)
    rng = np.random.default_rng(8)
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, len(types))
        links, end = dh_frames(p["a"], p["alpha"], p["d"], p["theta_offset"], types, convention, q, base, tool)
        np.testing.assert_allclose(chain.fk(q), end, atol=1e-13)
        np.testing.assert_allclose(chain.link_poses(q), links, atol=1e-13)


def test_fk_is_product_of_exponentials(chain):
    for q, _, _ in states(chain):
        np.testing.assert_allclose(chain.fk(q), poe(chain, q) @ chain.home, atol=1e-12)
        T_links = chain.link_poses(q)
        for i in range(chain.dof):
            expected = poe(chain, np.r_[q[: i + 1], np.zeros(chain.dof - i - 1)]) @ chain.link_frames_home[i]
            np.testing.assert_allclose(T_links[i], expected, atol=1e-12)
    np.testing.assert_allclose(chain.fk(np.zeros(chain.dof)), chain.home, atol=1e-14)


def test_fk_batch_matches_fk(chain):
    Q = np.random.default_rng(3).uniform(-3, 3, (17, chain.dof))
    np.testing.assert_allclose(chain.fk_batch(Q), np.array([chain.fk(q) for q in Q]), atol=0)
    assert chain.fk_batch(np.zeros((0, chain.dof))).shape == (0, 4, 4)


# --- Jacobians and screw derivatives vs finite differences ----------------------------------------

H = 1e-5


def test_space_jacobian_columns_are_current_screws(chain):
    for q, _, _ in states(chain):
        J = chain.jacobian_space(q)
        np.testing.assert_allclose(J, chain.screws(q).T, atol=0)
        for i in range(chain.dof):  # S_i(q) = Ad(exp(q1 S1)…exp(q_{i-1} S_{i-1})) S_i
            prefix = poe(chain, np.r_[q[:i], np.zeros(chain.dof - i)])
            np.testing.assert_allclose(J[:, i], lie.Ad(prefix) @ chain.screws_home[i], atol=1e-12)


def test_jacobians_match_finite_differences(chain):
    for q, qd, _ in states(chain):
        Tp, Tm = chain.fk(q + H * qd), chain.fk(q - H * qd)
        T = chain.fk(q)
        Vs = lie.log_se3(Tp @ np.linalg.inv(Tm)) / (2 * H)           # hat(Vs) = Ṫ T⁻¹ (to O(h²))
        Vb = lie.log_se3(np.linalg.inv(T) @ Tp) - lie.log_se3(np.linalg.inv(T) @ Tm)
        np.testing.assert_allclose(chain.jacobian_space(q) @ qd, Vs, atol=1e-8)
        np.testing.assert_allclose(chain.jacobian_body(q) @ qd, Vb / (2 * H), atol=1e-8)
        np.testing.assert_allclose(chain.jacobian_body(q), lie.Ad(np.linalg.inv(T)) @ chain.jacobian_space(q), atol=1e-12)


def test_screw_rates_match_finite_differences_and_brackets(chain):
    for q, qd, _ in states(chain):
        Sd = chain.screw_rates(q, qd)
        fd = (chain.screws(q + H * qd) - chain.screws(q - H * qd)) / (2 * H)
        np.testing.assert_allclose(Sd, fd, atol=1e-8)
        S = chain.screws(q)
        for j in range(chain.dof):  # Selig & Wu: dS_j/dt = Σ_{i<j} q̇_i [S_i, S_j]
            expected = sum((qd[i] * lie.bracket(S[i], S[j]) for i in range(j)), np.zeros(6))
            np.testing.assert_allclose(Sd[j], expected, atol=1e-12)
        np.testing.assert_allclose(chain.jacobian_dot(q, qd), Sd.T, atol=0)


def test_point_velocity_and_corrected_acceleration_match_finite_differences(chain):
    rng = np.random.default_rng(11)
    for q, qd, qdd in states(chain):
        p = rng.uniform(-0.3, 0.3, 3)

        def x(t):
            T = chain.fk(q + t * qd + 0.5 * t * t * qdd)
            return T[:3, :3] @ p + T[:3, 3]

        h = 1e-3  # fourth-order central stencils
        vel = (-x(2 * h) + 8 * x(h) - 8 * x(-h) + x(-2 * h)) / (12 * h)
        acc = (-x(2 * h) + 16 * x(h) - 30 * x(0) + 16 * x(-h) - x(-2 * h)) / (12 * h * h)
        np.testing.assert_allclose(chain.point_velocity(q, qd, p), vel, atol=1e-8)
        np.testing.assert_allclose(chain.point_acceleration(q, qd, qdd, p), acc, atol=1e-6)


def test_corrected_acceleration_formula_of_selig_wu(chain):
    """p̈ = {Σ q̈_i S_i + q̇_i² S_i² + 2 Σ_{i<j} q̇_i q̇_j S_i S_j} p with 4×4 screws, term by term."""
    rng = np.random.default_rng(12)
    for q, qd, qdd in states(chain):
        p = rng.uniform(-0.3, 0.3, 3)
        T = chain.fk(q)
        x = np.r_[T[:3, :3] @ p + T[:3, 3], 1.0]
        S = [lie.hat6(s) for s in chain.screws(q)]
        n = chain.dof
        op = sum(qdd[i] * S[i] + qd[i] ** 2 * S[i] @ S[i] for i in range(n))
        op = op + 2 * sum(qd[i] * qd[j] * S[i] @ S[j] for i in range(n) for j in range(i + 1, n))
        np.testing.assert_allclose(chain.point_acceleration(q, qd, qdd, p), (op @ x)[:3], atol=1e-11)


def test_default_point_is_end_effector_origin(chain):
    q, qd, qdd = next(states(chain))
    J = chain.jacobian_space(q)
    o = chain.fk(q)[:3, 3]
    V = J @ qd
    np.testing.assert_allclose(chain.point_velocity(q, qd), V[3:] + np.cross(V[:3], o), atol=1e-12)


# --- model data and bad input -------------------------------------------------------------------


def test_model_properties():
    chain, p, base, tool = random_dh_chain(5, "standard", "RRP")
    assert chain.dof == 3 and chain.joint_types == "RRP"
    assert chain.screws_home.shape == (3, 6) and chain.link_frames_home.shape == (3, 4, 4)
    np.testing.assert_allclose(chain.lower, [-np.pi, -np.pi, -np.inf])
    np.testing.assert_allclose(chain.upper, [np.pi, np.pi, np.inf])
    np.testing.assert_allclose(np.linalg.norm(chain.screws_home[:2, :3], axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(chain.screws_home[2, 3:]), 1.0, atol=1e-15)
    assert "RRP" in repr(chain)


def test_inertias_and_limits_are_stored():
    I = np.array([np.diag([0.1, 0.2, 0.25]), np.diag([0.3, 0.3, 0.1])])
    c = sk.Chain.from_dh([0.1, 0.2], [0.3, 0], [0, 0.1], masses=[1.0, 2.0], coms=[[0, 0, 0.1], [0.1, 0, 0]],
                         inertias=I, lower=[-1, -2], upper=[1, 2], name="two")
    np.testing.assert_allclose(c.masses, [1, 2])
    np.testing.assert_allclose(c.coms, [[0, 0, 0.1], [0.1, 0, 0]])
    np.testing.assert_allclose(c.inertias, I)
    np.testing.assert_allclose(c.lower, [-1, -2])
    assert c.name == "two"


S_REV = np.array([[0, 0, 1, 0, 0, 0.0]])


@pytest.mark.parametrize("kwargs,msg", [
    (dict(screws=np.array([[0, 0, 2, 0, 0, 0.0]]), home=np.eye(4)), "revolute screw"),
    (dict(screws=np.array([[0, 0, 1, 0, 0, 0.5]]), home=np.eye(4)), "revolute screw"),
    (dict(screws=np.array([[0, 0, 1, 0, 0, 1.0]]), home=np.eye(4), joint_types="P"), "prismatic screw"),
    (dict(screws=S_REV, home=np.eye(4), joint_types="X"), "joint type"),
    (dict(screws=S_REV, home=np.eye(4), joint_types="RR"), "joint_types"),
    (dict(screws=S_REV, home=np.diag([1, 1, 2, 1.0])), "rigid transform"),
    (dict(screws=S_REV, home=np.eye(3)), "shape"),
    (dict(screws=np.zeros((0, 6)), home=np.eye(4)), "1 to"),
    (dict(screws=np.array([[0, 0, np.nan, 0, 0, 0]]), home=np.eye(4)), "NaN"),
    (dict(screws=S_REV, home=np.eye(4), masses=[1.0], coms=[[0, 0, 0]], inertias=[np.diag([1, 1, 3.0])]), "not physical"),
    (dict(screws=S_REV, home=np.eye(4), masses=[-1.0], coms=[[0, 0, 0]], inertias=[np.eye(3)]), "negative mass"),
    (dict(screws=S_REV, home=np.eye(4), masses=[1.0]), "together"),
    (dict(screws=S_REV, home=np.eye(4), lower=[1.0], upper=[0.0]), "lower <= upper"),
    (dict(screws=S_REV, home=np.eye(4), lower=[np.inf], upper=[np.inf]), "lower < inf"),
    (dict(screws=S_REV, home=np.eye(4), masses=[0.0], coms=[[0, 0, 0]], inertias=[np.eye(3)]), "zero mass"),
    (dict(screws=S_REV, home=np.eye(4), joint_types=5), "joint_types must be"),
    (dict(screws=S_REV, home=np.eye(4), joint_types=[1]), "joint_types must be"),
    (dict(screws=np.tile(S_REV, (25, 1)), home=np.eye(4)), "1 to 24"),
    (dict(screws=S_REV + 0j, home=np.eye(4)), "real numbers"),
])
def test_bad_chain_input_raises_value_error(kwargs, msg):
    with pytest.raises(ValueError, match=msg):
        sk.Chain.from_screws(**kwargs)


def test_sixteen_joints_are_supported():
    rng = np.random.default_rng(16)
    chain = random_screw_chain(16, "R" * 10 + "P" * 6)
    q = rng.uniform(-1, 1, 16)
    np.testing.assert_allclose(chain.fk(q), poe(chain, q) @ chain.home, atol=1e-12)
    assert chain.jacobian_space(q).shape == (6, 16)


def test_joint_type_words_and_noisy_home_are_accepted():
    home = np.eye(4)
    home[3, :3] = 1e-17
    c = sk.Chain.from_screws(np.array([[0, 0, 1, 0, 0, 0.0], [0, 0, 0, 1, 0, 0]]), home, ["revolute", "prismatic"])
    assert c.joint_types == "RP"
    assert np.array_equal(c.home[3], [0, 0, 0, 1])


def test_bad_query_input_raises_value_error():
    c = CHAINS["dh-standard-RRRRRR"]
    with pytest.raises(ValueError, match=r"shape \(6,\)"):
        c.fk(np.zeros(5))
    with pytest.raises(ValueError, match="NaN"):
        c.jacobian_space([0, 0, 0, 0, 0, np.inf])
    with pytest.raises(ValueError, match="qd"):
        c.screw_rates(np.zeros(6), np.zeros(7))
    with pytest.raises(ValueError, match="shape"):
        c.fk_batch(np.zeros((3, 5)))
    with pytest.raises(ValueError, match="convention"):
        sk.Chain.from_dh([0], [0], [0], convention="craig")
