"""Closed-form inverse kinematics (Aydın & Kucuk; Pieper; Paden–Kahan subproblems).

Families (``classify(chain)``):

* ``spherical_wrist`` — axes 4, 5, 6 meet in a point; joints 1–3 any of RRR, RRP, RPR, PRR, RPP,
  PRP, PPR, PPP with any geometry. The wrist centre is decoupled; the positioning joints come in
  closed form when axes are parallel or intersecting, otherwise from Pieper's quartic (real
  roots isolated between its critical points, safeguarded Newton); the wrist angles of an Euler
  wrist (axis 5 perpendicular to 4 and 6) from the quaternion of the remaining rotation
  (Aydın–Kucuk eqs. 42–44), those of an oblique wrist from subproblems 2 and 1.
* ``three_parallel`` — axes 2, 3, 4 parallel. With axes 5, 6 intersecting (UR-type arms) by
  subproblems: q1, q5, q6, then the planar joints 2, 3, 4; with axes 5, 6 skew, (q1, q5) from a
  trigonometric quartic (two equations linear in their cosines and sines), then the same.

A chain whose family shows only from the tool side (a wrist at the base, axes 3, 4, 5 parallel)
is classified with ``reversed = True`` and solved through its reversed chain (joints 6 … 1) for
T⁻¹. Geometry within the 1e-9 tolerance of a family but not exactly in it is solved with every
branch Newton-refined on the actual chain.

Every returned solution is FK-verified: position within 1e-10 of the arm's reach, rotation within
1e-10 rad. With ``limits=True`` revolute angles are wrapped into the chain's limits and every 2π
copy inside them is returned (a revolute joint with infinite limits is wrapped to (−π, π]); with
``limits=False`` all revolute angles are in (−π, π]. An unreachable pose gives a (0, 6) array.
Singular poses: at θ5 = 0 (wrist axes 4 and 6 aligned) one representative per branch is returned
with θ4 taken from ``q_ref`` (else 0); with the wrist centre on the first axis, q1 is taken from
``q_ref`` (else 0); double roots (arm stretched) are returned once.

Poses must be rigid transforms whose rotation is orthonormal to 1e-6; else ValueError.
"""

from __future__ import annotations

from typing import Optional, Tuple

import numpy as np

from ._core import Chain
from ._core.ik import Classification, General6R, Solver, classify

__all__ = ["Classification", "General6R", "Solver", "classify", "general_6r", "solve", "solve_batch"]


def _solver(chain: Chain) -> Solver:
    """The chain's solver, built once and kept on the chain (a Chain is immutable)."""
    solver = getattr(chain, "_ik_solver", None)
    if solver is None:
        solver = Solver(chain)
        chain._ik_solver = solver
    return solver


def solve(chain: Chain, T, q_ref=None, limits: bool = True, return_flags: bool = False):
    """All inverse-kinematics solutions of ``chain`` for the pose ``T`` (4, 4).

    Returns an array (k, 6), sorted by distance to ``q_ref`` when it is given; with
    ``return_flags`` also (k,) uint8 flags (1: wrist singular, 2: wrist centre on axis 1).
    A 6R chain with no closed-form family is solved by the general 6R elimination (see
    ``general_6r``). Raises ValueError for bad input, or when the chain has neither."""
    sols, flags = _solver(chain).solve(T, q_ref, limits)
    return (sols, flags) if return_flags else sols


def solve_batch(chain: Chain, Ts, num_threads: int = 0, limits: bool = True) -> Tuple[np.ndarray, np.ndarray]:
    """Solutions for many poses Ts (m, 4, 4) in C++ threads (GIL released; 0 = all cores).

    Returns (solutions (K, 6), pose_index (K,)): row i solves Ts[pose_index[i]]."""
    return _solver(chain).solve_batch(Ts, num_threads, limits)


def general_6r(chain: Chain, T) -> np.ndarray:
    """All real solutions (k <= 16, 6) of a 6R chain for the pose T by Raghavan–Roth elimination
    (any geometry; angles in (-pi, pi], joint limits not applied), each fk-verified to 1e-10.

    The 14 equations A(theta3) X45 = B X12 (the third and fourth columns of
    Rz(theta3) G4 Rz(theta4) G5 Rz(theta5) G6 = G3^-1 Rz(-theta2) G2^-1 Rz(-theta1) G1^-1 T G7^-1 and the
    8 made from them) are fitted exactly from samples on a grid of angles; the left null space of B,
    half-angle tangents of theta4, theta5 and one multiplication by x4 give M(theta3) m = 0 (12 x 12).
    det M(theta3) is a trigonometric polynomial of degree 8, interpolated from 17 values and solved
    on the circle (``poly.trig_real_roots``); where it cannot resolve a root cluster the pose is
    redone by the 24 x 24 companion / QZ eigenvalues of M(x3) (``General6R(chain,
    method="eigenvalues")`` always does that). The other joints come from the null vectors,
    B X12 = A X45 and the remaining rotation, and every candidate is Newton-polished on fk.

    Chains with a closed-form family (``classify(chain).family != 'none'``: Pieper arms, parallel
    axes, the PUMA, UR arms) make the elimination degenerate; they are solved in closed form here.
    A chain within 1e-2 of a family (a calibrated arm whose wrist axes nearly meet) is solved both
    ways, the family's closed form Newton-polished on this chain, and the union returned; the
    elimination alone (which refuses nearly degenerate geometry after a self-check) is
    ``General6R(chain).solve(T)``. This is ``solve(chain, T, limits=False)``."""
    return solve(chain, T, limits=False)
