"""Projection interpolation (Selig & Wu section VI): Belta-Kumar with W = sum a_j a_j^T and
Hofer-Pottmann-Ravani with the points a_j (centred) give the same motion for random poses and
point sets in every basis; the regular tetrahedron gives W = I; Lagrange interpolates the poses and
the clamped bases their end poses; velocity screws and their derivatives (from the differentiated
polar decomposition) equal central finite differences; det M W <= 0 and coplanar points are refused."""

import numpy as np
import pytest

from reference import fd_twists
from screwkit import lie, motion

BASES = ["bernstein", "bspline", "lagrange"]


def _poses(rng, n, spread=0.6):
    return np.array([lie.exp_se3(np.concatenate([spread * rng.normal(size=3), rng.normal(size=3)])) for _ in range(n)])


def _fd_twists(M, ts, e=1e-6):
    return fd_twists(lambda x: M.sample(x)[0], ts, e)


@pytest.mark.parametrize("basis", BASES)
def test_belta_kumar_equals_hofer_pottmann_ravani(basis):
    rng = np.random.default_rng(BASES.index(basis))
    ts = np.linspace(0, 1, 21)
    for _ in range(10):
        poses = _poses(rng, 5)
        a = rng.normal(size=(int(rng.integers(4, 9)), 3))
        a -= a.mean(axis=0)
        hpr = motion.ProjectedMotion.from_points(poses, basis, a)
        bk = motion.ProjectedMotion(poses, basis, W=a.T @ a)
        np.testing.assert_allclose(hpr.W, a.T @ a, atol=1e-12)
        for x, y in zip(hpr.sample(ts), bk.sample(ts)):
            np.testing.assert_allclose(x, y, atol=1e-11)


def test_tetrahedron_gives_w_identity():
    tet = 0.5 * np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    m = motion.ProjectedMotion.from_points(_poses(np.random.default_rng(1), 3), "bernstein", tet)
    np.testing.assert_allclose(m.W, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(m.centre, 0.0, atol=1e-15)


@pytest.mark.parametrize("basis", BASES)
def test_end_poses_and_lagrange_nodes(basis):
    rng = np.random.default_rng(7)
    poses = _poses(rng, 5)
    m = motion.ProjectedMotion(poses, basis, W=np.diag([1.0, 2.0, 3.0]))
    G = m.sample([0.0, 1.0])[0]
    np.testing.assert_allclose(G[0], poses[0], atol=1e-12)
    np.testing.assert_allclose(G[1], poses[-1], atol=1e-12)
    if basis == "lagrange":
        np.testing.assert_allclose(m.sample(np.linspace(0, 1, 5))[0], poses, atol=1e-12)


@pytest.mark.parametrize("basis", BASES)
def test_velocity_screws_are_derivatives_of_the_poses(basis):
    rng = np.random.default_rng(11)
    poses = _poses(rng, 6, spread=0.4)
    a = rng.normal(size=(6, 3)) + 0.3  # not centred: the fit's translation moves with R
    m = motion.ProjectedMotion.from_points(poses, basis, a)
    ts = np.linspace(0.05, 0.95, 19)
    G, Q, Qd = m.sample(ts)
    for g in G:
        np.testing.assert_allclose(g[:3, :3].T @ g[:3, :3], np.eye(3), atol=1e-12)
    scale = 1 + np.abs(Q).max()
    np.testing.assert_allclose(Q, _fd_twists(m, ts), atol=1e-7 * scale)
    e = 1e-6
    fd = (m.sample(ts + e)[1] - m.sample(ts - e)[1]) / (2 * e)
    np.testing.assert_allclose(Qd, fd, atol=1e-6 * (1 + np.abs(fd).max()))
    # the HPR fit: R, d minimise sum |p_j - (R a_j + d)|^2 (no other nearby rigid motion does better)
    from scipy.spatial.transform import Rotation
    f = _basis_values(basis, len(poses), 0.37)
    p = sum(fi * (a @ P[:3, :3].T + P[:3, 3]) for fi, P in zip(f, poses))
    g = m.sample([0.37])[0][0]
    best = np.sum((p - (a @ g[:3, :3].T + g[:3, 3])) ** 2)
    for _ in range(20):
        dR = Rotation.from_rotvec(1e-3 * rng.normal(size=3)).as_matrix() @ g[:3, :3]
        dd = g[:3, 3] + 1e-3 * rng.normal(size=3)
        assert np.sum((p - (a @ dR.T + dd)) ** 2) >= best


def _basis_values(basis, n, t):
    """The interpolating functions at t, computed here independently (scipy for the B-splines)."""
    from math import comb
    if basis == "bernstein":
        return [comb(n - 1, i) * t ** i * (1 - t) ** (n - 1 - i) for i in range(n)]
    if basis == "lagrange":
        u = np.arange(n) / (n - 1)
        return [np.prod([(t - u[j]) / (u[i] - u[j]) for j in range(n) if j != i]) for i in range(n)]
    from scipy.interpolate import BSpline
    knots = np.concatenate([[0, 0, 0], np.linspace(0, 1, n - 2), [1, 1, 1]])
    return [BSpline(knots, np.eye(n)[i], 3)(t) for i in range(n)]


def test_bad_input():
    rng = np.random.default_rng(3)
    poses = _poses(rng, 4)
    flip = np.array([np.eye(4), np.diag([1.0, -1.0, -1.0, 1.0])])  # a half turn: M(1/2) is singular
    with pytest.raises(ValueError, match="det"):
        motion.ProjectedMotion(flip, "bernstein").sample([0.5])
    with pytest.raises(ValueError, match="coplanar"):
        motion.ProjectedMotion.from_points(poses, "bernstein", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
    with pytest.raises(ValueError, match="positive definite"):
        motion.ProjectedMotion(poses, "bernstein", W=np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match="basis"):
        motion.ProjectedMotion(poses, "hermite")
    with pytest.raises(ValueError, match="4 for cubic"):
        motion.ProjectedMotion(poses[:3], "bspline")
    with pytest.raises(ValueError, match="outside"):
        motion.ProjectedMotion(poses, "bernstein").sample([1.5])
    bad = poses.copy()
    bad[0, 0, 0] = 2.0
    with pytest.raises(ValueError, match="rigid"):
        motion.ProjectedMotion(bad, "bernstein")
