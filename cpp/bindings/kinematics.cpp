#include <cmath>
#include <sstream>

#include "convert.hpp"
#include "screwkit/kinematics/chain.hpp"

namespace screwkit::bind {

using py::arg;

namespace {

std::vector<JointType> parse_types(const py::object& obj, py::ssize_t n) {
  if (obj.is_none()) return std::vector<JointType>(n, JointType::Revolute);
  const char* usage = "joint_types must be a string of 'R'/'P' letters (e.g. 'RRPRRR') or a list of "
                      "'R', 'P', 'revolute', 'prismatic'";
  std::vector<JointType> types;
  auto one = [&](const std::string& s) {
    if (s == "R" || s == "r" || s == "revolute") return JointType::Revolute;
    if (s == "P" || s == "p" || s == "prismatic") return JointType::Prismatic;
    throw py::value_error("joint type '" + s + "' is not 'R' (revolute) or 'P' (prismatic); " + usage);
  };
  if (py::isinstance<py::str>(obj)) {
    for (char c : obj.cast<std::string>()) types.push_back(one(std::string(1, c)));
  } else if (py::isinstance<py::iterable>(obj)) {
    for (py::handle h : obj) {
      if (!py::isinstance<py::str>(h)) throw py::value_error(usage);
      types.push_back(one(h.cast<std::string>()));
    }
  } else {
    throw py::value_error(usage);
  }
  if (static_cast<py::ssize_t>(types.size()) != n) {
    throw py::value_error("joint_types has " + std::to_string(types.size()) + " entries, expected " +
                          std::to_string(n));
  }
  return types;
}

std::string types_str(const Chain& c) {
  std::string s;
  for (JointType t : c.joint_types()) s += (t == JointType::Revolute) ? 'R' : 'P';
  return s;
}

// Limits, inertias and name are optional on both constructors; applied after construction.
Chain with_inertias(const Chain& c, const py::object& masses, const py::object& coms, const py::object& inertias) {
  const py::ssize_t n = c.dof();
  const Array m = checked(masses, "masses", {n});
  const Array cm = checked(coms, "coms", {n, 3});
  const Array in = checked(inertias, "inertias", {n, 3, 3});
  std::vector<LinkInertia> li(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    li[i].mass = m.data()[i];
    li[i].com = Eigen::Map<const Vec3>(cm.data() + 3 * i);
    li[i].inertia = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(in.data() + 9 * i);
  }
  return c.with_inertias(li);
}

Chain with_joint_dynamics(const Chain& c, const py::object& damping, const py::object& armature) {
  const py::ssize_t n = c.dof();
  const Eigen::VectorXd b = damping.is_none() ? c.damping() : as_vector(damping, "damping", n);
  const Eigen::VectorXd a = armature.is_none() ? c.armature() : as_vector(armature, "armature", n);
  return c.with_joint_dynamics(b, a);
}

Chain apply_options(Chain c, const py::object& lower, const py::object& upper, const py::object& masses,
                   const py::object& coms, const py::object& inertias, const py::object& damping,
                   const py::object& armature, const std::string& name) {
  const py::ssize_t n = c.dof();
  if (!lower.is_none() || !upper.is_none()) {
    auto lim = [&](const py::object& o, const Eigen::VectorXd& dflt, const char* what) {
      if (o.is_none()) return dflt;
      const Array a = as_array(o, what);
      if (a.ndim() != 1 || a.shape(0) != n)
        throw py::value_error(std::string(what) + " must have shape (" + std::to_string(n) + ",), got shape " + shape_str(a));
      Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(a.data(), n);
      if (v.hasNaN()) throw py::value_error(std::string(what) + " contains NaN");
      return v;
    };
    c = c.with_limits(lim(lower, c.lower(), "lower"), lim(upper, c.upper(), "upper"));
  }
  if (!masses.is_none() || !coms.is_none() || !inertias.is_none()) {
    if (masses.is_none() || coms.is_none() || inertias.is_none())
      throw py::value_error("give masses (n,), coms (n,3) and inertias (n,3,3) together");
    c = with_inertias(c, masses, coms, inertias);
  }
  if (!damping.is_none() || !armature.is_none()) c = with_joint_dynamics(c, damping, armature);
  return c.with_name(name);
}

template <class F>
auto rethrow(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

py::array_t<double> jac_to_numpy(const Jacobian& J, bool transpose) {
  const py::ssize_t n = J.cols();
  py::array_t<double> out = transpose ? new_array<double>({n, 6}) : new_array<double>({6, n});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t r = 0; r < 6; ++r)
    for (py::ssize_t c = 0; c < n; ++c) {
      if (transpose) o(c, r) = J(r, c); else o(r, c) = J(r, c);
    }
  return out;
}

}  // namespace

void bind_kinematics(py::module_& m) {
  py::class_<Chain>(m, "Chain", py::dynamic_attr(), R"doc(
A serial chain of revolute (R) and prismatic (P) joints in product-of-exponentials form:

    T_base_ee(q) = exp(q1 S1) ... exp(qn Sn) M

S_i are the home joint screws [w; v] in the base frame, M = T_base_ee(0). Twists are [w; v],
Jacobians have rows [w; v]. "space" quantities are in the base frame, "body" ones in the
end-effector frame. A Chain is immutable; all queries are thread-safe.

Construct with Chain.from_screws or Chain.from_dh.)doc")
      .def_static(
          "from_screws",
          [](py::handle screws, py::handle home, py::object joint_types, py::object link_frames, py::object lower,
             py::object upper, py::object masses, py::object coms, py::object inertias, py::object damping,
             py::object armature, std::string name) {
            const Array S = checked(screws, "screws", {-1, 6});
            const py::ssize_t n = S.shape(0);
            std::vector<Twist> sv(n);
            for (py::ssize_t i = 0; i < n; ++i) sv[i] = Eigen::Map<const Twist>(S.data() + 6 * i);
            std::vector<Mat4> frames;
            if (!link_frames.is_none()) {
              const Array F = checked(link_frames, "link_frames", {n, 4, 4});
              for (py::ssize_t i = 0; i < n; ++i)
                frames.push_back(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(F.data() + 16 * i));
            }
            const Mat4 M = as_mat4(home, "home");
            const auto types = parse_types(joint_types, n);
            return rethrow([&] { return apply_options(Chain(sv, M, types, frames), lower, upper, masses, coms, inertias, damping, armature, name); });
          },
          arg("screws"), arg("home"), arg("joint_types") = py::none(), py::kw_only(), arg("link_frames") = py::none(),
          arg("lower") = py::none(), arg("upper") = py::none(), arg("masses") = py::none(), arg("coms") = py::none(),
          arg("inertias") = py::none(), arg("damping") = py::none(), arg("armature") = py::none(), arg("name") = "",
          R"doc(Chain from home screws (n,6) [w; v] in the base frame and home pose M (4,4).

joint_types: 'RRP…' string or list of 'R'/'P' (default all revolute). Revolute screws need
|w| = 1 and w.v = 0; prismatic ones w = 0 and |v| = 1. link_frames (n,4,4) are the home poses of
the link frames (default: on each joint axis, base-aligned). lower/upper: joint limits (default
[-pi, pi] revolute, (-inf, inf) prismatic). masses (n,), coms (n,3) and inertias (n,3,3, about
the centre of mass) are in each link's frame. damping (n,): viscous joint damping b_i (joint force
-b_i qd_i); armature (n,): reflected rotor inertia added to the mass matrix diagonal (default 0).)doc")
      .def_static(
          "from_dh",
          [](py::handle a, py::handle alpha, py::handle d, py::object theta_offset, py::object joint_types,
             std::string convention, py::object base, py::object tool, py::object lower, py::object upper,
             py::object masses, py::object coms, py::object inertias, py::object damping, py::object armature,
             std::string name) {
            const Array A = checked(a, "a", {-1});
            const py::ssize_t n = A.shape(0);
            const Eigen::VectorXd al = as_vector(alpha, "alpha", n), dd = as_vector(d, "d", n);
            const Eigen::VectorXd th = theta_offset.is_none() ? Eigen::VectorXd::Zero(n)
                                                              : as_vector(theta_offset, "theta_offset", n);
            const auto types = parse_types(joint_types, n);
            DHConvention conv;
            if (convention == "standard") conv = DHConvention::Standard;
            else if (convention == "modified") conv = DHConvention::Modified;
            else throw py::value_error("convention must be 'standard' or 'modified', got '" + convention + "'");
            std::vector<DHRow> rows(n);
            for (py::ssize_t i = 0; i < n; ++i) rows[i] = DHRow{A.data()[i], al[i], dd[i], th[i], types[i]};
            const Mat4 B = base.is_none() ? Mat4::Identity() : as_pose(base, "base");
            const Mat4 Tt = tool.is_none() ? Mat4::Identity() : as_pose(tool, "tool");
            return rethrow([&] { return apply_options(Chain::from_dh(rows, conv, B, Tt), lower, upper, masses, coms, inertias, damping, armature, name); });
          },
          arg("a"), arg("alpha"), arg("d"), arg("theta_offset") = py::none(), arg("joint_types") = py::none(),
          py::kw_only(), arg("convention") = "standard", arg("base") = py::none(), arg("tool") = py::none(),
          arg("lower") = py::none(), arg("upper") = py::none(), arg("masses") = py::none(), arg("coms") = py::none(),
          arg("inertias") = py::none(), arg("damping") = py::none(), arg("armature") = py::none(), arg("name") = "",
          R"doc(Chain from Denavit-Hartenberg parameters (n,) each.

convention='standard': T_{i-1,i} = Rz(theta) Tz(d) Tx(a) Rx(alpha), joint i about z_{i-1};
convention='modified' (Craig): T_{i-1,i} = Rx(alpha) Tx(a) Rz(theta) Tz(d), row i holding
alpha_{i-1}, a_{i-1}; joint i about z_i. theta = q + theta_offset (revolute), d = q + d
(prismatic). T_base_ee(0) = base . prod T_{i-1,i}(0) . tool; link frame i is DH frame i, in
which masses/coms/inertias are given. Other options as in from_screws.)doc")
      .def_property_readonly("dof", &Chain::dof, "number of joints n")
      .def_property_readonly("name", &Chain::name)
      .def_property_readonly("joint_types", &types_str, "'R'/'P' per joint, e.g. 'RRPRRR'")
      .def_property_readonly("screws_home", [](const Chain& c) {
        Jacobian J(6, c.dof());
        for (int i = 0; i < c.dof(); ++i) J.col(i) = c.screws_home()[i];
        return jac_to_numpy(J, true);
      }, "(n,6) home joint screws [w; v] in the base frame")
      .def_property_readonly("home", [](const Chain& c) { return to_numpy(c.home()); }, "(4,4) T_base_ee(0)")
      .def_property_readonly("link_frames_home", [](const Chain& c) {
        return stack(c.link_frames_home().data(), c.dof());
      }, "(n,4,4) T_base_Li(0)")
      .def_property_readonly("lower", &Chain::lower, "(n,) lower joint limits")
      .def_property_readonly("upper", &Chain::upper, "(n,) upper joint limits")
      .def_property_readonly("masses", [](const Chain& c) {
        Eigen::VectorXd m(c.dof());
        for (int i = 0; i < c.dof(); ++i) m[i] = c.inertias()[i].mass;
        return m;
      }, "(n,) link masses [kg]")
      .def_property_readonly("coms", [](const Chain& c) {
        Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> m(c.dof(), 3);
        for (int i = 0; i < c.dof(); ++i) m.row(i) = c.inertias()[i].com.transpose();
        return m;
      }, "(n,3) centres of mass in the link frames [m]")
      .def_property_readonly("inertias", [](const Chain& c) {
        std::vector<Mat3> I(c.dof());
        for (int i = 0; i < c.dof(); ++i) I[i] = c.inertias()[i].inertia;
        return stack(I.data(), c.dof());
      }, "(n,3,3) rotational inertias about the centres of mass, in the link frames [kg m^2]")
      .def_property_readonly("damping", &Chain::damping, "(n,) viscous joint damping b_i [N m s/rad or N s/m]")
      .def_property_readonly("armature", &Chain::armature, "(n,) armature: reflected rotor inertia [kg m^2 or kg]")
      .def("with_inertias", [](const Chain& c, py::object masses, py::object coms, py::object inertias) {
        return rethrow([&] { return with_inertias(c, masses, coms, inertias); });
      }, arg("masses"), arg("coms"), arg("inertias"),
         "A copy with link masses (n,), centres of mass (n,3) and inertias about them (n,3,3), in the link frames.")
      .def("with_joint_dynamics", [](const Chain& c, py::object damping, py::object armature) {
        return rethrow([&] { return with_joint_dynamics(c, damping, armature); });
      }, arg("damping") = py::none(), arg("armature") = py::none(),
         "A copy with joint damping and/or armature (n,) each (None keeps the current values).")
      .def("fk", [](const Chain& c, py::handle q) { return to_numpy(c.fk(VectorView(q, "q", c.dof()).map)); }, arg("q"),
           "T_base_ee(q) (4,4) = exp(q1 S1) ... exp(qn Sn) M.")
      .def("fk_batch", [](const Chain& c, py::handle Q) {
        const Array A = checked(Q, "Q", {-1, c.dof()});
        const py::ssize_t k = A.shape(0), n = c.dof();
        py::array_t<double> out = new_array<double>({k, 4, 4});
        double* o = out.mutable_data();
        const double* qd = A.data();
        {
          py::gil_scoped_release release;
          for (py::ssize_t i = 0; i < k; ++i) {
            const Mat4 T = c.fk(Eigen::Map<const Eigen::VectorXd>(qd + n * i, n));
            Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(o + 16 * i) = T;
          }
        }
        return out;
      }, arg("Q"), "fk for each row of Q (k,n) -> (k,4,4); releases the GIL.")
      .def("link_poses", [](const Chain& c, py::handle q) {
        const VectorView qv(q, "q", c.dof());
        std::vector<Mat4> T(c.dof());
        c.link_poses(qv.map, T.data());
        return stack(T.data(), c.dof());
      }, arg("q"), "(n,4,4) T_base_Li(q) = exp(q1 S1) ... exp(qi Si) T_base_Li(0).")
      .def("screws", [](const Chain& c, py::handle q) {
        return jac_to_numpy(c.jacobian_space(VectorView(q, "q", c.dof()).map), true);
      }, arg("q"), "(n,6) current joint screws S_i(q) [w; v] in the base frame.")
      .def("jacobian_space", [](const Chain& c, py::handle q) {
        return jac_to_numpy(c.jacobian_space(VectorView(q, "q", c.dof()).map), false);
      }, arg("q"), "(6,n) space Jacobian: twist [w; v] of the end effector in the base frame = J_s q_dot.")
      .def("jacobian_body", [](const Chain& c, py::handle q) {
        return jac_to_numpy(c.jacobian_body(VectorView(q, "q", c.dof()).map), false);
      }, arg("q"), "(6,n) body Jacobian Ad(T^-1) J_s: end-effector twist in the end-effector frame.")
      .def("screw_rates", [](const Chain& c, py::handle q, py::handle qd) {
        return jac_to_numpy(c.screw_rates(VectorView(q, "q", c.dof()).map, VectorView(qd, "qd", c.dof()).map), true);
      }, arg("q"), arg("qd"), "(n,6) dS_j/dt = sum_{i<j} qd_i [S_i, S_j] (Selig & Wu sec. II).")
      .def("jacobian_dot", [](const Chain& c, py::handle q, py::handle qd) {
        return jac_to_numpy(c.screw_rates(VectorView(q, "q", c.dof()).map, VectorView(qd, "qd", c.dof()).map), false);
      }, arg("q"), arg("qd"), "(6,n) time derivative of the space Jacobian (columns dS_j/dt).")
      .def("point_velocity", [](const Chain& c, py::handle q, py::handle qd, py::handle p) {
        return to_numpy(c.point_velocity(VectorView(q, "q", c.dof()).map, VectorView(qd, "qd", c.dof()).map, as_vec3(p, "p")));
      }, arg("q"), arg("qd"), arg("p") = py::make_tuple(0.0, 0.0, 0.0),
         "(3,) base-frame velocity of the point with end-effector coordinates p.")
      .def("point_acceleration", [](const Chain& c, py::handle q, py::handle qd, py::handle qdd, py::handle p) {
        return to_numpy(c.point_acceleration(VectorView(q, "q", c.dof()).map, VectorView(qd, "qd", c.dof()).map,
                                             VectorView(qdd, "qdd", c.dof()).map, as_vec3(p, "p")));
      }, arg("q"), arg("qd"), arg("qdd"), arg("p") = py::make_tuple(0.0, 0.0, 0.0),
         "(3,) base-frame acceleration of the end-effector point p by the corrected formula of\n"
         "Selig & Wu sec. II: {sum qdd_i S_i + qd_i^2 S_i^2 + 2 sum_{i<j} qd_i qd_j S_i S_j} p.")
      .def("__repr__", [](const Chain& c) {
        std::ostringstream os;
        os << "Chain(" << (c.name().empty() ? "" : "'" + c.name() + "', ") << types_str(c) << ")";
        return os.str();
      });
}

}  // namespace screwkit::bind
