"""Frenet-Serret and Bishop motions (Selig & Wu sections III-IV): frames orthonormal and
right-handed, the helix's Frenet frame in closed form and its Bishop normal turned by
phi = -integral of v tau from it, velocity screws q = g' g^-1 and their derivatives against central
finite differences of the sampled poses, the Bishop angular velocity free of a tangent component and
its frame continuous through inflection points (constant n2 on a planar curve), and clear errors."""

import numpy as np
import pytest

from reference import fd_twists
from screwkit import motion


def _fd_twists(M, ts, e=1e-5):
    return fd_twists(lambda x: M.sample(x)[0], ts, e)


def _check_frames(G):
    for g in G:
        R = g[:3, :3]
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert abs(np.linalg.det(R) - 1) <= 1e-12
        np.testing.assert_array_equal(g[3], [0, 0, 0, 1])


def test_helix_frame_and_screws():
    r, h = 0.8, 0.3
    c = motion.Helix(r, h, -3.0, 9.0)
    ts = np.linspace(-2.5, 8.5, 23)
    G, Q, Qd = motion.FrenetMotion(c).sample(ts)
    _check_frames(G)
    v = np.hypot(r, h)
    s, co = np.sin(ts), np.cos(ts)
    np.testing.assert_allclose(G[:, :3, 0], np.stack([-r * s, r * co, h * np.ones_like(ts)], 1) / v, atol=1e-14)
    np.testing.assert_allclose(G[:, :3, 1], np.stack([-co, -s, 0 * ts], 1), atol=1e-14)
    np.testing.assert_allclose(G[:, :3, 2], np.stack([h * s, -h * co, r * np.ones_like(ts)], 1) / v, atol=1e-14)
    # the Darboux vector of a helix is constant: v tau t + v kappa b = (0, 0, 1); q' = 0 (a screw motion)
    np.testing.assert_allclose(Q[:, :3], np.tile([0, 0, 1.0], (len(ts), 1)), atol=1e-14)
    np.testing.assert_allclose(Q[:, 3:], np.tile([0, 0, h], (len(ts), 1)), atol=1e-14)
    np.testing.assert_allclose(Qd, 0.0, atol=1e-14)
    np.testing.assert_allclose(Q, _fd_twists(motion.FrenetMotion(c), ts), atol=1e-8)


def test_spline_motion_screws_are_derivatives_of_the_poses():
    rng = np.random.default_rng(9)
    P = rng.normal(size=(6, 3))
    t = np.cumsum(rng.uniform(0.5, 1.5, 6))
    c = motion.cubic_spline(P, t)
    ts = rng.uniform(t[0] + 0.01, t[-1] - 0.01, 60)
    ts = ts[np.min(np.abs(ts[:, None] - t[None, :]), axis=1) > 1e-3]  # q' jumps at knots (p''' does)
    G, Q, Qd = motion.FrenetMotion(c).sample(ts)
    _check_frames(G)
    scale = 1 + np.abs(Q).max()
    np.testing.assert_allclose(Q, _fd_twists(motion.FrenetMotion(c), ts), atol=1e-7 * scale)
    e = 1e-5
    fd = (motion.FrenetMotion(c).sample(ts + e)[1] - motion.FrenetMotion(c).sample(ts - e)[1]) / (2 * e)
    np.testing.assert_allclose(Qd, fd, atol=1e-7 * (1 + np.abs(fd).max()))
    # the angular velocity is the Darboux vector: along t and b only, |w| = v sqrt(tau^2 + kappa^2)
    F = c.frenet_scalars(ts)
    np.testing.assert_allclose(np.einsum("ij,ij->i", Q[:, :3], G[:, :3, 1]), 0.0, atol=1e-12 * scale)
    np.testing.assert_allclose(np.linalg.norm(Q[:, :3], axis=1), F[:, 0] * np.hypot(F[:, 1], F[:, 2]), rtol=1e-12)


def test_frenet_frame_undefined_where_the_curvature_vanishes():
    line = motion.cubic_spline([[0, 0, 0], [1, 1, 0], [2, 2, 0]])
    with pytest.raises(ValueError, match=r"t = 0\.5"):
        motion.FrenetMotion(line).sample([0.5])


def test_bishop_on_a_helix_turns_from_the_frenet_normal_by_the_integrated_torsion():
    r, h = 0.8, 0.3
    c = motion.Helix(r, h, 0.0, 10.0)
    B = motion.BishopMotion(c)  # n1 = the Frenet normal at t_begin
    ts = np.linspace(0.0, 10.0, 41)
    G, Q, Qd = B.sample(ts)
    _check_frames(G)
    GF = motion.FrenetMotion(c).sample(ts)[0]
    n1 = G[:, :3, 1]
    phi = np.arctan2(np.einsum("ij,ij->i", n1, GF[:, :3, 2]), np.einsum("ij,ij->i", n1, GF[:, :3, 1]))
    v, tau = np.hypot(r, h), h / (r * r + h * h)
    np.testing.assert_allclose(np.angle(np.exp(1j * (phi + v * tau * ts))), 0.0, atol=1e-10)
    np.testing.assert_allclose(G[:, :3, 0], GF[:, :3, 0], atol=1e-14)  # the same tangent
    np.testing.assert_allclose(np.einsum("ij,ij->i", Q[:, :3], G[:, :3, 0]), 0.0, atol=1e-14)
    np.testing.assert_allclose(Q[1:-1], _fd_twists(B, ts[1:-1]), atol=1e-8)


def test_bishop_through_inflection_points():
    """A planar S-curve (curvature changes sign twice): the Frenet frame is undefined at the
    inflections and its binormal flips; the Bishop frame keeps n2 = the plane's normal, and its
    screws are the poses' derivatives throughout."""
    P = [[0, 0, 0], [1, 1, 0], [2, 0, 0], [3, -1, 0], [4, 0, 0], [5, 1, 0]]
    c = motion.cubic_spline(P, [0, 1, 2, 3, 4, 5])
    B = motion.BishopMotion(c, normal0=[0, 1, 0])
    ts = np.linspace(0.0, 5.0, 201)
    G, Q, Qd = B.sample(ts)
    _check_frames(G)
    n2 = G[:, :3, 2]
    np.testing.assert_allclose(np.abs(n2[:, 2]), 1.0, atol=1e-12)
    assert np.all(np.sign(n2[:, 2]) == np.sign(n2[0, 2]))  # no flip
    bz = motion.FrenetMotion(c).sample([1.0, 3.0])[0][:, 2, 2]  # at the crest and the trough
    assert abs(bz[0] + bz[1]) < 1e-12 and abs(abs(bz[0]) - 1) < 1e-12  # Frenet's binormal flips
    with pytest.raises(ValueError, match="undefined"):
        motion.FrenetMotion(c).sample([0.0])  # natural end: p'' = 0
    inner = ts[(np.abs(ts[:, None] - np.arange(6)[None, :]).min(axis=1) > 1e-3)]
    inner = inner[(inner > 1e-3) & (inner < 5 - 1e-3)]
    np.testing.assert_allclose(B.sample(inner)[1], _fd_twists(B, inner), atol=1e-7 * (1 + np.abs(Q).max()))
    e = 1e-5
    fd = (B.sample(inner + e)[1] - B.sample(inner - e)[1]) / (2 * e)
    np.testing.assert_allclose(B.sample(inner)[2], fd, atol=1e-7 * (1 + np.abs(fd).max()))
    np.testing.assert_allclose(np.einsum("ij,ij->i", Q[:, :3], G[:, :3, 0]), 0.0, atol=1e-14)


def test_bishop_bad_input():
    c = motion.Helix(1.0, 0.5, 0.0, 3.0)
    with pytest.raises(ValueError, match="parallel"):
        motion.BishopMotion(c, normal0=[0.0, 1.0, 0.5])  # the tangent at t = 0
    with pytest.raises(ValueError, match="outside"):
        motion.BishopMotion(c).sample([3.5])
    with pytest.raises(ValueError):
        motion.BishopMotion(c, normal0=[np.nan, 0, 0])
    with pytest.raises(ValueError, match="tol"):
        motion.BishopMotion(c, tol=-1.0)
    tiny = motion.BishopMotion(c, tol=1e-20)  # below round-off: clamped, and it ends
    np.testing.assert_allclose(tiny.sample([2.0])[0], motion.BishopMotion(c).sample([2.0])[0], atol=1e-11)
