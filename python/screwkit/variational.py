"""Forced discrete variational integrators (Ober-Blöbaum, Junge & Marsden, section 1).

Lagrangians L(q, v) with first and second derivatives (implement ``variational::Lagrangian`` in
C++ for your own):

    variational.ChainLagrangian(dynamics.Dynamics(chain))   # 1/2 v^T A(q) v - V(q), screw form
    variational.HarmonicOscillator(mass, stiffness, n=1)
    variational.Pendulum(mass, length, gravity=9.81)
    variational.DoublePendulum(m1, m2, l1, l2, gravity=9.81)
    variational.KeplerPolar(mass=1, gm=1)                    # q = (r, phi)

Forces f_L(q, v, u): ``JointTorques(n, damping=None)`` (f = u - b v), ``PolarThrust()``
(f = (0, r u)). A chain's joint damping is not part of L: pass ``JointTorques(n, chain.damping)``.

    vi = variational.VariationalIntegrator(system, h, method="midpoint", force=None)
    q1, p1 = vi.step(q0, p0, u=None)                 # u: (vi.samples, force.controls)
    Q, P = vi.simulate(q0, p0, N, controls=None)     # (N+1, n) each; controls (N, samples, m); in C++
    p_minus, p_plus = vi.legendre(q0, q1, u=None)    # forced discrete Legendre transforms (eq. 1.10)

Methods: "midpoint" (L_d = h L((q0+q1)/2, (q1-q0)/h), f^- = f^+ = h/2 f_L at the midpoint),
"trapezoid" (L_d = h/2 [L(q0, v) + L(q1, v)], f^- = h/2 f_L(q0, v, u_1), f^+ = h/2 f_L(q1, v, u_2)),
both order 2; "lobatto2", "lobatto3": Lobatto IIIA-IIIB, orders 2 and 4. Momenta p are the discrete
Legendre transforms; start from p0 = system.momentum(q0, v0). The energy is system.hamiltonian(q, p).
"""

from ._core import variational as _v

Lagrangian = _v.Lagrangian
ChainLagrangian = _v.ChainLagrangian
HarmonicOscillator = _v.HarmonicOscillator
Pendulum = _v.Pendulum
DoublePendulum = _v.DoublePendulum
KeplerPolar = _v.KeplerPolar
Force = _v.Force
JointTorques = _v.JointTorques
PolarThrust = _v.PolarThrust
VariationalIntegrator = _v.VariationalIntegrator

__all__ = ["Lagrangian", "ChainLagrangian", "HarmonicOscillator", "Pendulum", "DoublePendulum", "KeplerPolar",
           "Force", "JointTorques", "PolarThrust", "VariationalIntegrator"]
