"""Space curves (screwkit.motion), p and its first four derivatives: cubic splines against scipy's, C2 continuity from the pieces'
own coefficients, derivatives against finite differences, and the Frenet-Serret scalars against
the closed forms of the helix and of the twisted cubic (t, t^2, t^3); bad input is refused."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from screwkit import lie, motion


def _points(rng, m):
    return rng.normal(size=(m, 3)), np.cumsum(rng.uniform(0.2, 1.5, m))


@pytest.mark.parametrize("m", [2, 3, 7, 25])
@pytest.mark.parametrize("end", ["natural", "clamped"])
def test_spline_matches_scipy_and_its_derivatives(m, end):
    rng = np.random.default_rng(m + (end == "clamped"))
    P, t = _points(rng, m)
    d0, d1 = rng.normal(size=3), rng.normal(size=3)
    if end == "natural":
        c, ref = motion.cubic_spline(P, t), CubicSpline(t, P, bc_type="natural")
    else:
        c = motion.cubic_spline(P, t, end="clamped", d_begin=d0, d_end=d1)
        ref = CubicSpline(t, P, bc_type=((1, d0), (1, d1)))
    ts = np.linspace(t[0], t[-1], 301)
    J = c.jets(ts)
    for r in range(4):
        np.testing.assert_allclose(J[:, r], ref(ts, r), atol=1e-10 * (1 + np.abs(ref(ts, r)).max()))
    np.testing.assert_allclose(c.jets(t)[:, 0], P, atol=1e-13)  # through the points
    assert c.t_begin == t[0] and c.t_end == t[-1]


def test_spline_is_c2_at_its_knots():
    """From the pieces' coefficients (local powers): the left piece at its end equals the right
    piece at its start in p, p', p''."""
    rng = np.random.default_rng(3)
    P, t = _points(rng, 9)
    c = motion.cubic_spline(P, t)
    C, b = c.coeffs, np.asarray(c.breaks)
    for k in range(len(C) - 1):
        h = b[k + 1] - b[k]
        left = [C[k] @ np.array([h ** i for i in range(4)]), C[k] @ np.array([0, 1, 2 * h, 3 * h * h]),
                C[k] @ np.array([0, 0, 2, 6 * h])]
        right = [C[k + 1][:, 0], C[k + 1][:, 1], 2 * C[k + 1][:, 2]]
        for a, r in zip(left, right):
            np.testing.assert_allclose(a, r, atol=1e-12)
    np.testing.assert_allclose(c.jets([t[0], t[-1]])[:, 2], 0.0, atol=1e-12)  # natural ends


def test_jets_are_derivatives():
    rng = np.random.default_rng(4)
    P, t = _points(rng, 6)
    c = motion.cubic_spline(P, t)
    ts = rng.uniform(t[0], t[-1], 50)
    e = 1e-6
    J, Jp, Jm = c.jets(ts), c.jets(ts + e), c.jets(ts - e)
    for r in range(3):
        fd = (Jp[:, r] - Jm[:, r]) / (2 * e)
        near_knot = np.min(np.abs(ts[:, None] - t[None, :]), axis=1) < 2 * e
        np.testing.assert_allclose(J[~near_knot, r + 1], fd[~near_knot], atol=1e-6 * (1 + np.abs(fd).max()))


def test_helix_frenet_scalars():
    r, h = 0.7, 0.25
    c = motion.Helix(r, h, 0.0, 4 * np.pi)
    ts = np.linspace(0, 4 * np.pi, 40)
    F = c.frenet_scalars(ts)
    np.testing.assert_allclose(F[:, 0], np.hypot(r, h), rtol=1e-14)
    np.testing.assert_allclose(F[:, 1], r / (r * r + h * h), rtol=1e-14)
    np.testing.assert_allclose(F[:, 2], h / (r * r + h * h), rtol=1e-14)
    J = c.jets(ts)
    np.testing.assert_allclose(J[:, 0], np.stack([r * np.cos(ts), r * np.sin(ts), h * ts], axis=1), atol=1e-15)


def test_twisted_cubic_as_a_piecewise_polynomial():
    """(t, t^2, t^3) in two pieces: kappa = 2 sqrt(9t^4 + 9t^2 + 1) / (1 + 4t^2 + 9t^4)^(3/2) and
    tau = 3 / (9t^4 + 9t^2 + 1)."""
    def local(b):  # coefficients of (s + b, (s + b)^2, (s + b)^3) in powers of s
        return np.array([[b, 1, 0, 0], [b * b, 2 * b, 1, 0], [b ** 3, 3 * b * b, 3 * b, 1]])
    c = motion.PiecewisePolynomial([-1.0, 0.3, 2.0], np.stack([local(-1.0), local(0.3)]))
    ts = np.linspace(-1, 2, 61)
    F = c.frenet_scalars(ts)
    q = 9 * ts ** 4 + 9 * ts ** 2 + 1
    np.testing.assert_allclose(F[:, 1], 2 * np.sqrt(q) / (1 + 4 * ts ** 2 + 9 * ts ** 4) ** 1.5, rtol=1e-12)
    np.testing.assert_allclose(F[:, 2], 3 / q, rtol=1e-12)
    np.testing.assert_allclose(c.jets(ts)[:, 3], np.tile([0.0, 0.0, 6.0], (len(ts), 1)), atol=1e-12)
    np.testing.assert_allclose(c.jets(ts)[:, 4], 0.0, atol=1e-12)  # p'''' of a cubic


def test_straight_line_has_zero_curvature_and_torsion():
    c = motion.cubic_spline([[0, 0, 0], [1, 2, 3], [2, 4, 6]])
    F = c.frenet_scalars([0.2, 1.0, 1.7])
    np.testing.assert_allclose(F[:, 1:], 0.0, atol=1e-12)
    # unevenly spaced on the line: p'' != 0 but parallel to p' (p' x p'' is rounding noise)
    c = motion.cubic_spline([[0, 0, 0], [0.3, 0.6, 0.9], [2, 4, 6], [2.2, 4.4, 6.6]], [0, 0.7, 1.1, 3.0])
    F = c.frenet_scalars(np.linspace(0, 3, 31))
    np.testing.assert_allclose(F[:, 1:], 0.0, atol=1e-12)  # (was tau ~ 1e13 from the noise)


def test_bad_input():
    rng = np.random.default_rng(5)
    P, t = _points(rng, 4)
    with pytest.raises(ValueError, match="increasing"):
        motion.cubic_spline(P, t[::-1])
    with pytest.raises(ValueError, match="2 points"):
        motion.cubic_spline(P[:1], t[:1])
    with pytest.raises(ValueError):
        motion.cubic_spline(P[:, :2], t)
    bad = P.copy()
    bad[1, 1] = np.nan
    with pytest.raises(ValueError):
        motion.cubic_spline(bad, t)
    with pytest.raises(ValueError, match="d_begin"):
        motion.cubic_spline(P, t, end="clamped")
    with pytest.raises(ValueError, match="natural"):
        motion.cubic_spline(P, t, end="periodic")
    with pytest.raises(ValueError, match="radius"):
        motion.Helix(0.0, 1.0, 0.0, 1.0)
    with pytest.raises(ValueError):
        motion.PiecewisePolynomial([0.0, 1.0], np.zeros((2, 3, 4)))
    with pytest.raises(ValueError):
        motion.cubic_spline(P, t).jets([0.0, np.inf])


def test_helix_in_a_frame():
    """Helix(frame=F): p = R p_0 + o, derivatives rotated; the Frenet scalars do not change."""
    rng = np.random.default_rng(2)
    F = lie.exp_se3(rng.normal(size=6))
    a, b = motion.Helix(0.4, 0.1, -1.0, 3.0), motion.Helix(0.4, 0.1, -1.0, 3.0, frame=F)
    ts = np.linspace(-1.0, 3.0, 17)
    Ja, Jb = a.jets(ts), b.jets(ts)
    np.testing.assert_allclose(Jb[:, 0], Ja[:, 0] @ F[:3, :3].T + F[:3, 3], atol=1e-14)
    np.testing.assert_allclose(Jb[:, 1:], Ja[:, 1:] @ F[:3, :3].T, atol=1e-14)
    np.testing.assert_allclose(b.frenet_scalars(ts), a.frenet_scalars(ts), rtol=1e-12)
    np.testing.assert_allclose(b.frame, F, atol=0)
    with pytest.raises(ValueError, match="rotation|rigid"):
        motion.Helix(0.4, 0.1, 0.0, 1.0, frame=np.diag([1.0, 1.0, 2.0, 1.0]))
