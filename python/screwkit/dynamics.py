"""Rigid-body dynamics of a serial chain in screw form (Selig & Wu section V, eq. 29).

    A(q) qdd + C(q, qd) qd + b qd - tau_g(q) = tau

Everything is computed in the base frame from the current joint screws s_i(q) and the link
spatial inertias N_l(q) (twists [w; v], wrenches [M; F]): the mass matrix by composite rigid
bodies, A_ij = s_i^T C_max(i,j) s_j; inverse dynamics by recursive Newton-Euler; dA/dq_k and the
Christoffel symbols B_ijk of eq. (29) in closed form from Lie brackets [s_i, s_k].

    d = dynamics.Dynamics(chain, gravity=(0, 0, -9.81))
    d.mass_matrix(q)                  # (n, n), armature on the diagonal
    d.bias(q, qd)                     # C(q, qd) qd          (Drake: CalcBiasTerm)
    d.gravity_forces(q)               # tau_g = -dV/dq       (Drake: CalcGravityGeneralizedForces)
    d.inverse_dynamics(q, qd, qdd)    # tau (damping -b qd and gravity included)
    d.forward_dynamics(q, qd, tau)    # qdd
    d.kinetic_energy(q, qd), d.potential_energy(q)
    d.mass_matrix_derivatives(q)      # (n, n, n), [k] = dA/dq_k
    d.coriolis_coefficients(q)        # (n, n, n), B[i] @ qd @ qd = (C qd)_i
    d.inverse_dynamics_batch(Q, QD, QDD), d.forward_dynamics_batch(Q, QD, TAU)   # (m, n), GIL released

Joint damping b and armature (reflected rotor inertia) come from the chain:
``chain.with_joint_dynamics(damping=..., armature=...)``.
"""

from ._core import dynamics as _dynamics

Dynamics = _dynamics.Dynamics
spatial_inertia = _dynamics.spatial_inertia

__all__ = ["Dynamics", "spatial_inertia"]
