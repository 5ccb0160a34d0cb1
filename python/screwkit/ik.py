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

A 6R chain with no closed-form family (special axes as in the Kinova Jaco 2 and Gen3 lite, xArm6,
FANUC CRX, Yaskawa HC10, ROKAE xMate; a calibrated arm near a family; a general geometry) is
solved by the general 6R elimination (``General6R``), with the best-conditioned grouping of its
joints; so is one with a single prismatic joint (RRPRRR as the Stanford arm; near a family, within
5e-4, that family's closed form on the chain, Newton-polished). Only chains that cannot have
isolated solutions (fewer than 6 independent motions, e.g. coaxial axes), that do not have 6
joints, or that have two or more prismatic joints and no family raise.

Every returned solution is FK-verified: position within 1e-10 of the arm's reach, rotation within
1e-10 rad. With ``limits=True`` revolute angles are wrapped into the chain's limits: each branch
once, every joint in the 2π copy nearest ``q_ref`` (else nearest the middle of its limits), or with
``all_copies=True`` every 2π copy inside them (a revolute joint with infinite limits is wrapped to
(−π, π]); with ``limits=False`` all revolute angles are in (−π, π]. ``max_solutions`` caps the
rows (with ``q_ref``, the nearest are kept). An unreachable or non-finite result is a (0, 6)
array; ``explain=True`` also returns a :class:`Diagnosis` that says why.
Singular poses: at θ5 = 0 or π (wrist axes 4 and 6 aligned) one representative per branch is
returned, moved along the branch's self-motion (θ4 + δ, θ6 ∓ δ) so that every joint is inside its
limits when one can be: θ4 nearest ``q_ref`` (else the middle of the feasible interval, which
``explain=True`` reports); with the wrist centre on the first axis, q1 is taken from ``q_ref``
(else 0) and, when that puts a joint outside its limits (or without ``q_ref`` and with joint 1
limited), moved to the feasible q1 nearest ``q_ref``'s, else the middle of the widest feasible arc;
double roots (arm stretched) are returned once.

Poses must be rigid transforms whose rotation is orthonormal to 1e-6; else ValueError.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, Optional, Tuple

import numpy as np

from ._core import Chain
from ._core.ik import Classification, General6R, Solver, classify

__all__ = ["Classification", "Diagnosis", "General6R", "Solver", "classify", "general_6r", "solve", "solve_batch"]


def _solver(chain: Chain) -> Solver:
    """The chain's solver, built once and kept on the chain (a Chain is immutable)."""
    solver = getattr(chain, "_ik_solver", None)
    if solver is None:
        solver = Solver(chain)
        chain._ik_solver = solver
    return solver


@dataclass(frozen=True)
class Diagnosis:
    """Why ``solve`` returned what it did.

    ``status``: ``'solved'``, ``'unreachable'`` (no solution even without joint limits) or
    ``'outside_limits'`` (solutions exist, none with every joint inside its limits);
    ``message``: the same in words; ``blocking``: for ``'outside_limits'``, how many of the
    unlimited solutions have joint j (0-based) outside its limits, {j: count};
    ``free_intervals``: {joint (0-based): (k, 2) intervals} for the two joints a singular pose frees,
    row by row (NaN for rows where that joint is not free). The wrist's (θ4, joint 3; joint 2 for a
    family of the reversed chain), for rows flagged wrist-singular: the range over which the row,
    moved along its self-motion (θ4 + δ, θ6 ∓ δ), keeps joints 4 and 6 inside their limits (±inf
    without limits, a point when the wrist is only nearly singular). Joint 1's (q1, joint 0; joint 5
    reversed), for rows flagged position-singular (the wrist centre on axis 1): the range of q1
    over which the branch re-solved at that q1 keeps every joint inside the limits (a 5° grid, the
    ends bisected to ~1e-5 rad; ±inf without limits, within joint 1's limits)."""

    status: str
    message: str
    blocking: Dict[int, int] = field(default_factory=dict)
    free_intervals: Dict[int, np.ndarray] = field(default_factory=dict)


def _diagnose(chain: Chain, solver: Solver, T, sols, free, limits: bool) -> Diagnosis:
    reversed_family = solver.classification.reversed
    free = {2 if reversed_family else 3: free[:, :2], 5 if reversed_family else 0: free[:, 2:]}
    if len(sols):
        return Diagnosis("solved", f"{len(sols)} solution(s)", {}, free)
    unlimited = solver.solve(T, None, False)[0] if limits else sols
    if len(unlimited) == 0:
        return Diagnosis("unreachable", "the pose is unreachable: no solution even without joint limits",
                         {}, free)
    blocking: Dict[int, int] = {}
    for q in unlimited:
        for j in np.flatnonzero(~solver.joints_inside(q)):
            blocking[int(j)] = blocking.get(int(j), 0) + 1
    joints = ", ".join(f"joint {j} ({c} of {len(unlimited)})" for j, c in sorted(blocking.items()))
    return Diagnosis("outside_limits", f"{len(unlimited)} solution(s) without joint limits, none inside them: "
                     f"{joints or 'at a singular wrist, no representative inside the limits'}",
                     blocking, free)


def solve(chain: Chain, T, q_ref=None, limits: bool = True, return_flags: bool = False, all_copies: bool = False,
          max_solutions: Optional[int] = None, explain: bool = False):
    """All inverse-kinematics solutions of ``chain`` for the pose ``T`` (4, 4).

    Returns an array (k, 6), sorted by distance to ``q_ref`` when it is given; with
    ``return_flags`` also (k,) uint8 flags (1: wrist singular, 2: wrist centre on axis 1); with
    ``explain`` also a :class:`Diagnosis` (last). ``all_copies``: every 2π copy inside the limits
    (default: each branch once); ``max_solutions``: at most this many rows. Raises ValueError for
    bad input, or for a chain that cannot be solved (naming why)."""
    solver = _solver(chain)
    sols, flags, free = solver.solve(T, q_ref, limits, all_copies, _cap(max_solutions), True)
    out = (sols, flags) if return_flags else (sols,)
    if explain:
        out += (_diagnose(chain, solver, T, sols, free, limits),)
    return out if len(out) > 1 else sols


def _cap(max_solutions: Optional[int]) -> int:
    if max_solutions is None:
        return 0
    try:
        ok = int(max_solutions) == max_solutions and max_solutions >= 1
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise ValueError(f"max_solutions must be a positive integer or None, got {max_solutions!r}")
    return int(max_solutions)


def solve_batch(chain: Chain, Ts, num_threads: int = 0, limits: bool = True, all_copies: bool = False,
                max_solutions: Optional[int] = None) -> Tuple[np.ndarray, np.ndarray]:
    """Solutions for many poses Ts (m, 4, 4) in C++ threads (GIL released; 0 = all cores, and at
    most as many as the machine has; a thread that cannot start leaves its poses to the others).

    Returns (solutions (K, 6), pose_index (K,)): row i solves Ts[pose_index[i]]. ``all_copies``
    and ``max_solutions`` (per pose) as in :func:`solve`."""
    return _solver(chain).solve_batch(Ts, num_threads, limits, all_copies, _cap(max_solutions))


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

    That grouping of the joints (theta6 eliminated) degenerates for special axes (intersecting or
    parallel pairs: a_i = 0, alpha_i = 0 or pi); the loop closure holds as well started at another
    joint or read from the tool to the base, so six groupings exist, each eliminating a different
    joint (``General6R(chain, eliminate=j)``, ``General6R.roles``). ``General6R(chain)`` keeps the
    best conditioned of those that pass a self-check (probe poses give back their angles):
    preferably one whose theta3 no two solutions share, or every solution shares with another (a
    symmetry, as on the FANUC CRX, Yaskawa HC10 and ROKAE xMate, whose solutions pair up with the
    same last two joints: det M is then +-q^2, q of degree 4 fitted to the samples, its roots the
    double roots), and whose candidates are accurate before the Newton polish, then, on a survey of
    16 more poses, the one that misses the fewest generating
    angles, then redoes the fewest poses by the eigenvalues (the fastest). ``method='auto'`` (the
    default) then uses the eigenvalues directly if the determinant could not resolve three in four
    of the survey's poses (``General6R(chain, eliminate=j)`` takes that grouping as it is, without
    the survey: 'auto' is then the determinant). One prismatic joint is allowed: the grouping that
    makes it theta3, its displacement the root (eigenvalues of M(d3) = M0 + d3 M1 + d3^2 M2). Chains with a closed-form family (``classify(chain).family != 'none'``) are
    solved in closed form here; every other 6R chain by the elimination. This is
    ``solve(chain, T, limits=False)``."""
    return solve(chain, T, limits=False)
