"""Kinematics of six commercial 6R arms with special axes but no closed-form family, from their
makers' URDF/xacro files (joint origins xyz/rpy and axes, base to flange, and joint limits), as
published in the makers' public ROS description packages:

* Kinova Jaco 2 (j2n6s300, curved 60 degree wrist): kinova-ros, kinova_description/urdf/j2n6s300.xacro
* Kinova Gen3 lite (6 DOF): ros_kortex, kortex_description/arms/gen3_lite/6dof/urdf/gen3_lite_macro.xacro
  (the file's angles are rounded: 1.5708, 3.1416)
* UFactory xArm6: xarm_ros2, xarm_description/urdf/xarm6/xarm6.urdf.xacro (rounded angles too)
* FANUC CRX-10iA: fanuc_description, fanuc_crx_description/urdf/crx10ia_urdf_macro.xacro
* Yaskawa Motoman HC10: ros-industrial motoman, motoman_hc10_support/urdf/hc10_macro.xacro
* ROKAE xMate CR7: rokae_ros2, rokae_description/urdf/xMateCR7.urdf.xacro (no flange frame)

URDF: T_parent_child(q) = Origin(xyz, rpy) Rot(axis, q); rpy is fixed-axis roll-pitch-yaw.
"""

import numpy as np

import screwkit as sk
from screwkit import lie

PI = np.pi


def _rpy(r, p, y):
    """Rz(y) Ry(p) Rx(r) (URDF's fixed-axis roll, pitch, yaw)."""
    return lie.exp_so3([0, 0, y]) @ lie.exp_so3([0, p, 0]) @ lie.exp_so3([r, 0, 0])


def _origin(xyz, rpy):
    M = np.eye(4)
    M[:3, :3] = _rpy(*rpy)
    M[:3, 3] = xyz
    return M


def _J(xyz, rpy, axis=(0, 0, 1)):
    return xyz, rpy, axis


ARMS = {
    "kinova_jaco2": (
        [_J([0, 0, 0.15675], [0, PI, 0]), _J([0, 0.0016, -0.11875], [-PI / 2, 0, PI]), _J([0, -0.410, 0], [0, PI, 0]),
         _J([0, 0.2073, -0.0114], [-PI / 2, 0, PI]), _J([0, -0.03703, -0.06414], [PI / 3, 0, PI]),
         _J([0, -0.03703, -0.06414], [PI / 3, 0, PI])],
        ([0, 0, -0.16], [PI, 0, PI / 2]),
        [(-2 * PI, 2 * PI), (0.8203047484373349, 5.462880558742252), (0.3316125578789226, 5.951572749300664),
         (-2 * PI, 2 * PI), (-2 * PI, 2 * PI), (-2 * PI, 2 * PI)]),
    "kinova_gen3_lite": (
        [_J([0, 0, 0.12825], [0, 0, 0]), _J([0, -0.03, 0.115], [1.5708, 0, 0]), _J([0, 0.28, 0], [-3.1416, 0, 0]),
         _J([0, -0.14, 0.02], [1.5708, 0, 0]), _J([0.0285, 0, 0.105], [0, 1.5708, 0]),
         _J([-0.105, 0, 0.0285], [0, -1.5708, 0])],
        None,
        [(-2.68, 2.68), (-2.61, 2.61), (-2.61, 2.61), (-2.6, 2.6), (-2.53, 2.53), (-2.6, 2.6)]),
    "ufactory_xarm6": (
        [_J([0, 0, 0.267], [0, 0, 0]), _J([0, 0, 0], [-1.5708, 0, 0]), _J([0.0535, -0.2845, 0], [0, 0, 0]),
         _J([0.0775, 0.3425, 0], [-1.5708, 0, 0]), _J([0, 0, 0], [1.5708, 0, 0]),
         _J([0.076, 0.097, 0], [-1.5708, 0, 0])],
        None,
        [(-2 * PI, 2 * PI), (-2.059, 2.0944), (-3.927, 0.19198), (-2 * PI, 2 * PI), (-1.69297, PI), (-2 * PI, 2 * PI)]),
    "fanuc_crx10ia": (
        [_J([0, 0, 0.245], [0, 0, 0]), _J([0, 0, 0], [0, 0, 0], (0, 1, 0)), _J([0, 0, 0.54], [0, 0, 0], (0, -1, 0)),
         _J([0, 0, 0], [0, 0, 0], (-1, 0, 0)), _J([0.54, 0, 0], [0, 0, 0], (0, -1, 0)),
         _J([0, -0.15, 0], [0, 0, 0], (-1, 0, 0))],
        ([0.16, 0, 0], [0, 0, 0]),
        [(-3.316126, 3.316126), (-3.139847, 3.139847), (-1.239184, 4.380776), (-3.316126, 3.316126),
         (-3.139847, 3.139847), (-3.926991, 3.926991)]),
    "yaskawa_hc10": (
        [_J([0, 0, 0.275], [0, 0, 0]), _J([0, 0, 0], [0, 0, 0], (0, 1, 0)), _J([0, 0, 0.7], [0, 0, 0], (0, -1, 0)),
         _J([0, 0, -0.5], [0, 0, 0]), _J([0, 0.162, 0], [0, 0, 0], (0, -1, 0)), _J([0, 0, 0], [0, 0, 0])],
        ([0, 0, -0.13], [PI, 0, 0]),
        [(-PI, PI), (-PI, PI), (-0.087266, 6.195919), (-PI, PI), (-PI, PI), (-PI, PI)]),
    "rokae_xmate_cr7": (
        [_J([0, 0, 0], [0, 0, 0]), _J([0, 0, 0.296], [0, 0, 0], (0, 1, 0)), _J([0, 0, 0.49], [0, 0, 0], (0, -1, 0)),
         _J([0, 0, 0.36], [0, 0, 0]), _J([0, -0.151, 0], [0, 0, 0], (0, -1, 0)), _J([0, 0, 0.1265], [0, 0, 0])],
        None,
        [(-3.054, 3.054)] * 6),
}


def arm(name):
    """The chain of ARMS[name]: screws of the URDF's joints at home, home pose base -> flange."""
    joints, tool, limits = ARMS[name]
    F = np.eye(4)
    screws, frames = [], []
    for xyz, rpy, axis in joints:
        F = F @ _origin(xyz, rpy)
        frames.append(F.copy())
        w = F[:3, :3] @ np.array(axis, float)
        w /= np.linalg.norm(w)
        screws.append(np.r_[w, -np.cross(w, F[:3, 3])])
    home = F @ (_origin(*tool) if tool else np.eye(4))
    lower, upper = np.array(limits).T
    return sk.Chain.from_screws(np.array(screws), home, "RRRRRR", link_frames=np.array(frames), lower=lower,
                                upper=upper, name=name)
