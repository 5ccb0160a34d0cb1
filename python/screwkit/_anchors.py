"""The anchors that `screwkit bench` (and bench/) compare with, built from a screwkit chain: each
returns None when its library is not installed."""

from __future__ import annotations

import numpy as np

from ._frames import joint_frames_home
from .lie import inverse_se3


class DrakeModel:
    """Drake's MultibodyPlant of a chain (:func:`screwkit.drake.plant_from_chain`, gravity ``g`` in the
    base frame) with one call per quantity, each setting the state it needs: fk(q) (a RigidTransform),
    jacobian_space(q), mass_matrix(q), bias(q, qd), gravity_forces(q), inverse_dynamics(q, qd, qdd)
    (gravity and damping included)."""

    def __init__(self, chain, gravity):
        from pydrake.multibody.tree import JacobianWrtVariable, MultibodyForces

        from .drake import plant_from_chain

        self.plant, self.ee = plant_from_chain(chain, gravity=gravity)
        self.ctx = self.plant.CreateDefaultContext()
        self.W = self.plant.world_frame()
        self.forces = MultibodyForces(self.plant)
        self.kV = JacobianWrtVariable.kV

    def _set(self, q, qd=None):
        self.plant.SetPositions(self.ctx, q)
        if qd is not None:
            self.plant.SetVelocities(self.ctx, qd)

    def fk(self, q):
        self._set(q)
        return self.plant.CalcRelativeTransform(self.ctx, self.W, self.ee)

    def jacobian_space(self, q):
        """Drake's spatial-velocity Jacobian of the end-effector frame's point at the world origin."""
        X = self.fk(q)
        return self.plant.CalcJacobianSpatialVelocity(self.ctx, self.kV, self.ee, X.inverse().translation(), self.W, self.W)

    def mass_matrix(self, q):
        self._set(q)
        return self.plant.CalcMassMatrix(self.ctx)

    def bias(self, q, qd):
        self._set(q, qd)
        return self.plant.CalcBiasTerm(self.ctx)

    def gravity_forces(self, q):
        self._set(q)
        return self.plant.CalcGravityGeneralizedForces(self.ctx)

    def inverse_dynamics(self, q, qd, qdd):
        self._set(q, qd)
        self.plant.CalcForceElementsContribution(self.ctx, self.forces)   # gravity and joint damping
        return self.plant.CalcInverseDynamics(self.ctx, qdd, self.forces)


def pinocchio_model(chain):
    """(model, data, ee frame id) of a Pinocchio model with the chain's kinematics, inertias and
    armature (no damping): joint i moves the frame J_i of :func:`joint_frames_home` about or along
    its axis, link i's inertia is expressed in J_i, and the frame "ee" is the chain's home pose M
    in the last joint's frame. Pinocchio's motions are [v; w]. None without Pinocchio; ValueError for
    a chain with joint damping, which Pinocchio's dynamics leaves out."""
    try:
        import pinocchio as pin
    except ImportError:
        return None
    if np.any(np.asarray(chain.damping) != 0.0):
        raise ValueError("pinocchio_model: the chain has joint damping, which Pinocchio's rnea and aba leave out")
    T_J, axes = joint_frames_home(chain)
    frames0 = np.asarray(chain.link_frames_home, dtype=float)
    model = pin.Model()
    parent, T_parent = 0, np.eye(4)
    for i, kind in enumerate(chain.joint_types):
        X = inverse_se3(T_parent) @ T_J[i]
        joint = pin.JointModelRevoluteUnaligned(axes[i]) if kind == "R" else pin.JointModelPrismaticUnaligned(axes[i])
        parent = model.addJoint(parent, joint, pin.SE3(X[:3, :3], X[:3, 3]), f"joint{i + 1}")
        X_JL = inverse_se3(T_J[i]) @ frames0[i]
        inertia = pin.Inertia(float(chain.masses[i]), np.asarray(chain.coms[i], float), np.asarray(chain.inertias[i], float))
        model.appendBodyToJoint(parent, pin.SE3(X_JL[:3, :3], X_JL[:3, 3]).act(inertia), pin.SE3.Identity())
        T_parent = T_J[i]
    X = inverse_se3(T_parent) @ np.asarray(chain.home, dtype=float)
    ee = model.addFrame(pin.Frame("ee", parent, pin.SE3(X[:3, :3], X[:3, 3]), pin.FrameType.OP_FRAME))
    model.armature = np.asarray(chain.armature, dtype=float).copy()
    return model, model.createData(), ee


def eaik_dh(dh):
    """EAIK's DhRobot(alpha, a, d) of a standard DH table (zero offsets, no base or tool), or None."""
    try:
        from eaik.IK_DH import DhRobot
    except ImportError:
        return None
    return DhRobot(dh.alpha, dh.a, dh.d)


def ik_geo_robot(eaik_robot, family):
    """IK-Geo's Robot.<family>(H, P) from EAIK's remodelled axes H and offsets P (p45 = p56 = 0, as the
    spherical families need), or None. Its end frame is base-aligned at q = 0: it takes and returns
    (R R_homeᵀ)ᵀ, the rotation transposed."""
    try:
        import ik_geo
    except ImportError:
        return None
    H, P = eaik_robot.getRemodeled_H().T.copy(), eaik_robot.getRemodeled_P().T.copy()
    return getattr(ik_geo.Robot, family)(H.tolist(), P.tolist())
