"""screwkit: screw theory, kinematics and mechanics of robot arms (C++17 core, Python face).

Conventions: twist = [w; v], wrench = [M; F], power = wrench . twist; poses are 4x4 float64
arrays T_a_b (pose of frame b in frame a); joint vectors are (n,) arrays; SI units, radians;
quaternions are [s, x, y, z] (scalar first).
"""

from ._core import Chain
from . import control, dmoc, dynamics, ik, lie, motion, poly, robots, variational

__all__ = ["Chain", "control", "dmoc", "dynamics", "ik", "lie", "motion", "poly", "robots", "variational"]
__version__ = "0.1.0"
