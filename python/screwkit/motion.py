"""Space curves for interpolated rigid-body motions (Selig & Wu, sections III-IV).

A curve gives p(t) and its first four derivatives (``jets(ts)`` -> (m, 5, 3)) and the Frenet-Serret
scalars (``frenet_scalars(ts)`` -> (m, 3): arc-length speed v, curvature kappa, torsion tau).
Motions along a curve, ``M.sample(ts) -> (poses (m, 4, 4), twists q = g' g^-1 [w; v] (m, 6),
their derivatives (m, 6))``:

    motion.FrenetMotion(curve)   # R = [t n b], w = v tau t + v kappa b (section III); ValueError
                                 # naming t where kappa = 0
    motion.BishopMotion(curve, normal0=None, tol=1e-13)   # R = [t n1 n2], w = t x t' (section IV):
                                 # n1 parallel-transported (adaptive RK4), defined through inflections;
                                 # normal0 defaults to the Frenet normal at t_begin

    c = motion.cubic_spline(points, t)                    # C2, natural ends (p'' = 0)
    c = motion.cubic_spline(points, t, end="clamped", d_begin=v0, d_end=v1)
    c = motion.Helix(radius, pitch, t_begin, t_end, frame=None)   # R (r cos t, r sin t, h t) + o, frame (R, o)
    c = motion.PiecewisePolynomial(breaks, coeffs)        # coeffs (pieces, 3, degree + 1), local powers
"""

from ._core import motion as _motion

Curve = _motion.Curve
PiecewisePolynomial = _motion.PiecewisePolynomial
Helix = _motion.Helix
Motion = _motion.Motion
ProjectedMotion = _motion.ProjectedMotion
FrenetMotion = _motion.FrenetMotion
BishopMotion = _motion.BishopMotion


def follow_path(chain, motion, theta0, ts, rtol: float = 1e-10, atol: float = 1e-12, min_sigma: float = 1e-4,
                gain: float = 0.0, order: int = 1):
    """Path-following inverse kinematics (Selig & Wu section V, eq. 24): joint angles (m, 6) at the
    increasing times ts, from theta0 at ts[0], integrating theta' = J_s^-1 q(t) (q the motion's
    velocity screw) by Dormand-Prince 5(4) with error control (rtol, atol); gain > 0 adds the
    closed-loop term gain * log(g T(theta)^-1), which pulls the end-effector pose T back onto g(t)
    (the drift decays like exp(-gain t)). ValueError naming t where the smallest singular value of
    J_s falls below min_sigma (a singularity ahead). order=2 integrates the second-order form
    (eq. 26-28), theta'' = J_s^-1 (q' - J_s' theta') with J_s' theta' from the joint screws' Lie
    brackets, from theta' = J_s^-1 q at ts[0]; there gain is the lambda of eq. (34), a velocity-level
    correction lambda (J_s^-1 q - theta')."""
    return _motion.follow_path(chain, motion, theta0, ts, rtol, atol, min_sigma, gain, order)


def cubic_spline(points, t=None, end: str = "natural", d_begin=None, d_end=None) -> PiecewisePolynomial:
    """The C2 cubic spline through points (m, 3) at increasing parameters t (default 0, 1, ..., m - 1):
    end="natural" (p'' = 0 at both ends) or "clamped" (p' = d_begin, d_end there)."""
    import numpy as np

    points = np.asarray(points, dtype=float)
    if t is None:
        t = np.arange(len(points), dtype=float) if points.ndim == 2 else np.zeros(0)
    if end == "clamped" and (d_begin is None or d_end is None):
        raise ValueError("a clamped spline needs d_begin and d_end, the end tangents (3,)")
    return _motion.cubic_spline(points, t, end, d_begin, d_end)


def path_drift(chain, motion, ts, thetas):
    """The drift of a joint path against the exact motion: (m, 2) rotation angle (rad) and position
    error (m) of T(theta_k) against g(t_k), from the twist log(g T^-1) = [w; v] (|w|, and the
    position error |p_g - p_T| directly)."""
    import numpy as np

    from . import lie

    G = motion.sample(ts)[0]
    out = np.empty((len(G), 2))
    for k, (g, th) in enumerate(zip(G, thetas)):
        T = chain.fk(th)
        out[k] = np.linalg.norm(lie.log_se3(g @ lie.inverse_se3(T))[:3]), np.linalg.norm(g[:3, 3] - T[:3, 3])
    return out


__all__ = ["Curve", "PiecewisePolynomial", "Helix", "cubic_spline", "Motion", "ProjectedMotion", "FrenetMotion", "BishopMotion", "follow_path", "path_drift"]
