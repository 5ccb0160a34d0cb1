"""Joint frames of a chain at home, shared by the bridges to other libraries (Drake, Pinocchio)."""

from __future__ import annotations

import numpy as np


def joint_frames_home(chain):
    """Per joint i, the home pose T_J (4, 4) in the base frame of a frame J_i whose orientation is
    link frame i's at home and whose origin is link frame i's origin, for a revolute joint projected
    onto its axis; and the joint's axis (3,) in J_i (w for a revolute joint, v for a prismatic one,
    of the home screw [w; v]). A joint rotates or slides J_i about or along that axis."""
    screws = np.asarray(chain.screws_home, dtype=float)
    frames0 = np.asarray(chain.link_frames_home, dtype=float)
    T_J = np.repeat(np.eye(4)[None], chain.dof, axis=0)
    axes = np.empty((chain.dof, 3))
    for i, kind in enumerate(chain.joint_types):
        w, v = screws[i, :3], screws[i, 3:]
        R, o = frames0[i][:3, :3], frames0[i][:3, 3]
        if kind == "R":
            p0 = np.cross(w, v)   # the axis' point closest to the base origin (|w| = 1)
            T_J[i, :3, 3] = p0 + np.dot(w, o - p0) * w
            axes[i] = R.T @ w
        else:
            T_J[i, :3, 3] = o
            axes[i] = R.T @ v
        T_J[i, :3, :3] = R
    return T_J, axes
