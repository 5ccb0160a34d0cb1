"""Joint-torque controllers (C++ objects; torque(t, q, qd) allocates nothing) and a closed-loop
simulator on screwkit's own forward dynamics.

    c = control.PathFollowingController(model, motion, lam, k_pose=0.0)
        # Selig & Wu eq. (35) plus gravity, damping and a pose term:
        # qdd* = J_s^-1 (z_ref' + lam (z_ref - z) - J_s' qd), tau = inverse dynamics at qdd*,
        # z = J_s qd, z_ref = q(t) + k_pose log(g(t) T(q)^-1). On the model z_ref - z decays like
        # exp(-lam t); the body-frame pose error xi = log(T^-1 g) obeys
        # xi' = -k_pose xi + dexp_{-xi}^-1 Ad(g)^-1 (z_ref - z), so it decays like exp(-min(lam, k_pose) t).
    c.errors(t, q, qd)           # (q - z, z_ref - z, log(g T^-1)), twists [w; v]
    traj = control.JointTrajectory.from_motion(chain, motion, knots, q_start)   # closed-form IK path
    c = control.ComputedTorqueController(model, traj, kp, kd)
    c = control.OpenLoopController(t, tau)       # torques interpolated linearly between samples
    q, qd, tau = control.simulate(plant_dynamics, c, q0, qd0, ts, dt=1e-3)      # RK4, GIL released

``model`` and ``plant_dynamics`` are :class:`screwkit.dynamics.Dynamics`; pass different ones to
simulate a model mismatch (e.g. a payload). ``screwkit.drake.simulate`` runs the same controllers
in Drake's simulator.
"""

from ._core import control as _control

Controller = _control.Controller
PathFollowingController = _control.PathFollowingController
ComputedTorqueController = _control.ComputedTorqueController
OpenLoopController = _control.OpenLoopController
JointTrajectory = _control.JointTrajectory
simulate = _control.simulate

__all__ = ["Controller", "PathFollowingController", "ComputedTorqueController", "OpenLoopController", "JointTrajectory",
           "simulate"]
