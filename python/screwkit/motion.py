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
    c = motion.Helix(radius, pitch, t_begin, t_end)       # (r cos t, r sin t, h t)
    c = motion.PiecewisePolynomial(breaks, coeffs)        # coeffs (pieces, 3, degree + 1), local powers
"""

from ._core import motion as _motion

Curve = _motion.Curve
PiecewisePolynomial = _motion.PiecewisePolynomial
Helix = _motion.Helix
FrenetMotion = _motion.FrenetMotion
BishopMotion = _motion.BishopMotion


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


__all__ = ["Curve", "PiecewisePolynomial", "Helix", "cubic_spline", "FrenetMotion", "BishopMotion"]
