#include <vector>

#include "convert.hpp"
#include "screwkit/dynamics/dynamics.hpp"

namespace screwkit::bind {

using py::arg;
using dynamics::Dynamics;

namespace {

Eigen::MatrixXd dense(const JointMatrix& A) { return A; }
Eigen::VectorXd dense(const JointVector& v) { return v; }

// (n, n, n) array from n matrices: out[k] = M[k].
py::array_t<double> stack_n(const JointMatrix* M, int n) {
  py::array_t<double> out = new_array<double>({n, n, n});
  auto o = out.mutable_unchecked<3>();
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) o(k, i, j) = M[k](i, j);
  return out;
}

// Rows k of three (m, n) arrays through f(q_k, x_k, y_k) -> (n,), the GIL released.
template <class F>
py::array_t<double> batch(const Dynamics& d, const py::handle& A, const py::handle& B, const py::handle& C,
                          const char* na, const char* nb, const char* nc, F&& f) {
  const py::ssize_t n = d.dof();
  const Array a = checked(A, na, {-1, n});
  const py::ssize_t m = a.shape(0);
  const Array b = checked(B, nb, {m, n}), c = checked(C, nc, {m, n});
  py::array_t<double> out = new_array<double>({m, n});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < m; ++k) {
      using V = Eigen::Map<const Eigen::VectorXd>;
      const JointVector r = f(V(a.data() + k * n, n), V(b.data() + k * n, n), V(c.data() + k * n, n));
      for (py::ssize_t i = 0; i < n; ++i) o[k * n + i] = r[i];
    }
  }
  return out;
}

}  // namespace

void bind_dynamics(py::module_& m) {
  py::class_<Dynamics>(m, "Dynamics", R"doc(
Rigid-body dynamics of a Chain in screw form (Selig & Wu eq. 29), everything in the base frame:

    A(q) qdd + C(q, qd) qd + b qd - tau_g(q) = tau

with the chain's link inertias, joint damping b and armature (added to A's diagonal), in the
uniform gravity field `gravity` (base frame, m/s^2). Immutable and thread-safe.)doc")
      .def(py::init([](const Chain& chain, const py::handle& gravity) {
             return Dynamics(chain, as_vec3(gravity, "gravity"));
           }),
           arg("chain"), arg("gravity") = py::make_tuple(0.0, 0.0, -9.81))
      .def_property_readonly("chain", &Dynamics::chain)
      .def_property_readonly("gravity", [](const Dynamics& d) { return Vec3(d.gravity()); })
      .def_property_readonly("dof", &Dynamics::dof)
      .def("mass_matrix", [](const Dynamics& d, const py::handle& q) {
        return dense(d.mass_matrix(VectorView(q, "q", d.dof()).map));
      }, arg("q"), "(n,n) A_ij = s_i^T C_max(i,j) s_j + armature (composite rigid bodies, base frame).")
      .def("bias", [](const Dynamics& d, const py::handle& q, const py::handle& qd) {
        return dense(d.bias(VectorView(q, "q", d.dof()).map, VectorView(qd, "qd", d.dof()).map));
      }, arg("q"), arg("qd"), "(n,) C(q, qd) qd = B_ijk qd_j qd_k (Drake's CalcBiasTerm).")
      .def("gravity_forces", [](const Dynamics& d, const py::handle& q) {
        return dense(d.gravity_forces(VectorView(q, "q", d.dof()).map));
      }, arg("q"), "(n,) tau_g = -dV/dq (Drake's CalcGravityGeneralizedForces).")
      .def("inverse_dynamics", [](const Dynamics& d, const py::handle& q, const py::handle& qd, const py::handle& qdd) {
        const py::ssize_t n = d.dof();
        return dense(d.inverse_dynamics(VectorView(q, "q", n).map, VectorView(qd, "qd", n).map, VectorView(qdd, "qdd", n).map));
      }, arg("q"), arg("qd"), arg("qdd"),
         "(n,) tau = A qdd + C qd + b qd - tau_g by recursive Newton-Euler in the base frame.")
      .def("forward_dynamics", [](const Dynamics& d, const py::handle& q, const py::handle& qd, const py::handle& tau) {
        const py::ssize_t n = d.dof();
        return dense(d.forward_dynamics(VectorView(q, "q", n).map, VectorView(qd, "qd", n).map, VectorView(tau, "tau", n).map));
      }, arg("q"), arg("qd"), arg("tau"), "(n,) qdd = A^-1 (tau - C qd - b qd + tau_g).")
      .def("inverse_dynamics_batch", [](const Dynamics& d, const py::handle& Q, const py::handle& QD, const py::handle& QDD) {
        return batch(d, Q, QD, QDD, "Q", "QD", "QDD", [&](const auto& q, const auto& qd, const auto& qdd) {
          return d.inverse_dynamics(q, qd, qdd);
        });
      }, arg("Q"), arg("QD"), arg("QDD"), "inverse_dynamics for each row of (m,n) arrays -> (m,n); releases the GIL.")
      .def("forward_dynamics_batch", [](const Dynamics& d, const py::handle& Q, const py::handle& QD, const py::handle& TAU) {
        return batch(d, Q, QD, TAU, "Q", "QD", "TAU", [&](const auto& q, const auto& qd, const auto& tau) {
          return d.forward_dynamics(q, qd, tau);
        });
      }, arg("Q"), arg("QD"), arg("TAU"), "forward_dynamics for each row of (m,n) arrays -> (m,n); releases the GIL.")
      .def("kinetic_energy", [](const Dynamics& d, const py::handle& q, const py::handle& qd) {
        return d.kinetic_energy(VectorView(q, "q", d.dof()).map, VectorView(qd, "qd", d.dof()).map);
      }, arg("q"), arg("qd"), "1/2 qd^T A qd.")
      .def("potential_energy", [](const Dynamics& d, const py::handle& q) {
        return d.potential_energy(VectorView(q, "q", d.dof()).map);
      }, arg("q"), "V = -sum_l m_l g . c_l (zero with every centre of mass at the base origin).")
      .def("mass_matrix_derivatives", [](const Dynamics& d, const py::handle& q) {
        std::vector<JointMatrix> dA(d.dof());  // heap: kMaxDof matrices would take 110 KB of stack
        d.mass_matrix_derivatives(VectorView(q, "q", d.dof()).map, dA.data());
        return stack_n(dA.data(), d.dof());
      }, arg("q"), "(n,n,n): [k] = dA/dq_k, in closed form from the joint screws' Lie brackets.")
      .def("coriolis_coefficients", [](const Dynamics& d, const py::handle& q) {
        std::vector<JointMatrix> B(d.dof());
        d.coriolis_coefficients(VectorView(q, "q", d.dof()).map, B.data());
        return stack_n(B.data(), d.dof());
      }, arg("q"), "(n,n,n) B[i,j,k] = 1/2 (dA_ij/dq_k + dA_ik/dq_j - dA_jk/dq_i) (eq. 29): B[i] qd qd = (C qd)_i.")
      .def("__repr__", [](const Dynamics& d) {
        return "Dynamics(" + (d.chain().name().empty() ? std::string("chain") : "'" + d.chain().name() + "'") + ", " +
               std::to_string(d.dof()) + " joints)";
      });
  m.def("spatial_inertia", [](double mass, const py::handle& com, const py::handle& inertia) {
    return dynamics::spatial_inertia(mass, as_vec3(com, "com"), as_mat3(inertia, "inertia"));
  }, arg("mass"), arg("com"), arg("inertia"),
     "(6,6) spatial inertia about the frame origin, wrench = N twist: [[I_c + m c^ c^T, m c^], [m c^T, m 1]].");
}

}  // namespace screwkit::bind
