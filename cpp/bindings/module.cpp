#include "convert.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "screwkit C++ core: Lie groups, serial chains (see the Python package for docs)";
  auto lie = m.def_submodule("lie", "SO(3), SE(3), twists [ω; v], wrenches [M; F], quaternions");
  screwkit::bind::bind_lie(lie);
  screwkit::bind::bind_kinematics(m);
  auto ik = m.def_submodule("ik", "closed-form inverse kinematics");
  screwkit::bind::bind_ik(ik);
  auto poly = m.def_submodule("poly", "resultants, matrix-polynomial eigenvalues, homotopy continuation");
  screwkit::bind::bind_poly(poly);
  auto motion = m.def_submodule("motion", "space curves and interpolated rigid-body motions");
  screwkit::bind::bind_motion(motion);
  auto dynamics = m.def_submodule("dynamics", "rigid-body dynamics in screw form");
  screwkit::bind::bind_dynamics(dynamics);
  auto control = m.def_submodule("control", "path-following and computed-torque controllers");
  screwkit::bind::bind_control(control);
  auto variational = m.def_submodule("variational", "forced discrete variational integrators");
  screwkit::bind::bind_variational(variational);
  auto dmoc = m.def_submodule("dmoc", "discrete mechanics and optimal control: Problem 2.5 transcribed");
  screwkit::bind::bind_dmoc(dmoc);
}
