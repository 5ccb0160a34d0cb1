#include "convert.hpp"
#include "screwkit/variational/integrator.hpp"
#include "screwkit/variational/lagrangian.hpp"

namespace screwkit::bind {

using py::arg;
using namespace screwkit::variational;

namespace {

Scheme as_scheme(const std::string& s) {
  if (s == "midpoint") return Scheme::Midpoint;
  if (s == "trapezoid") return Scheme::Trapezoid;
  if (s == "lobatto2") return Scheme::Lobatto2;
  if (s == "lobatto3") return Scheme::Lobatto3;
  throw py::value_error("method must be 'midpoint', 'trapezoid', 'lobatto2' or 'lobatto3', got '" + s + "'");
}

Eigen::VectorXd dense(const JointVector& v) { return v; }
Eigen::MatrixXd dense(const JointMatrix& m) { return m; }

/// One step's controls (samples, controls), checked; an empty array for None.
Array step_controls(const VariationalIntegrator& vi, const py::handle& u) {
  if (u.is_none()) return Array();
  return checked(u, "u", {vi.samples(), vi.controls()});
}

LagrangianJet jet(const Lagrangian& L, const py::handle& q, const py::handle& v, bool second) {
  LagrangianJet j;
  L.eval(VectorView(q, "q", L.dof()).map, VectorView(v, "v", L.dof()).map, j, second);
  return j;
}

}  // namespace

void bind_variational(py::module_& m) {
  py::class_<Lagrangian>(m, "Lagrangian", "A Lagrangian L(q, v) with first and second derivatives.")
      .def_property_readonly("dof", &Lagrangian::dof)
      .def("value", [](const Lagrangian& L, const py::handle& q, const py::handle& v) { return jet(L, q, v, false).L; },
           arg("q"), arg("v"), "L(q, v).")
      .def("gradients", [](const Lagrangian& L, const py::handle& q, const py::handle& v) {
        const LagrangianJet j = jet(L, q, v, false);
        return py::make_tuple(dense(j.Lq), dense(j.Lv));
      }, arg("q"), arg("v"), "(dL/dq, dL/dv), (n,) each.")
      .def("hessians", [](const Lagrangian& L, const py::handle& q, const py::handle& v) {
        const LagrangianJet j = jet(L, q, v, true);
        return py::make_tuple(dense(j.Lqq), dense(j.Lqv), dense(j.Lvv));
      }, arg("q"), arg("v"), "(L_qq, L_qv, L_vv), (n, n) each; L_qv[i, j] = d2L/dq_i dv_j.")
      .def("momentum", [](const Lagrangian& L, const py::handle& q, const py::handle& v) {
        return dense(L.momentum(VectorView(q, "q", L.dof()).map, VectorView(v, "v", L.dof()).map));
      }, arg("q"), arg("v"), "Legendre transform p = dL/dv.")
      .def("velocity", [](const Lagrangian& L, const py::handle& q, const py::handle& p) {
        return dense(L.velocity(VectorView(q, "q", L.dof()).map, VectorView(p, "p", L.dof()).map));
      }, arg("q"), arg("p"), "The v with dL/dv(q, v) = p.")
      .def("energy", [](const Lagrangian& L, const py::handle& q, const py::handle& v) {
        return L.energy(VectorView(q, "q", L.dof()).map, VectorView(v, "v", L.dof()).map);
      }, arg("q"), arg("v"), "E = dL/dv . v - L.")
      .def("hamiltonian", [](const Lagrangian& L, const py::handle& q, const py::handle& p) {
        return L.hamiltonian(VectorView(q, "q", L.dof()).map, VectorView(p, "p", L.dof()).map);
      }, arg("q"), arg("p"), "H(q, p) = E(q, v(q, p)).");
  py::class_<ChainLagrangian, Lagrangian>(m, "ChainLagrangian", py::is_final(),
                                          "L = 1/2 v^T A(q) v - V(q) of a serial chain (gravity, armature) in screw form.")
      .def(py::init<dynamics::Dynamics>(), arg("dynamics"))
      .def_property_readonly("dynamics", &ChainLagrangian::dynamics);
  py::class_<HarmonicOscillator, Lagrangian>(m, "HarmonicOscillator", py::is_final(), "L = 1/2 m |v|^2 - 1/2 k |q|^2.")
      .def(py::init<double, double, int>(), arg("mass") = 1.0, arg("stiffness") = 1.0, arg("n") = 1);
  py::class_<Pendulum, Lagrangian>(m, "Pendulum", py::is_final(), "L = 1/2 m l^2 v^2 + m g l cos q.")
      .def(py::init<double, double, double>(), arg("mass") = 1.0, arg("length") = 1.0, arg("gravity") = 9.81);
  py::class_<DoublePendulum, Lagrangian>(m, "DoublePendulum", py::is_final(),
                                         "Planar double pendulum of point masses, absolute angles from the downward vertical.")
      .def(py::init<double, double, double, double, double>(), arg("m1") = 1.0, arg("m2") = 1.0, arg("l1") = 1.0,
           arg("l2") = 1.0, arg("gravity") = 9.81);
  py::class_<KeplerPolar, Lagrangian>(m, "KeplerPolar", py::is_final(),
                                      "L = 1/2 m (r'^2 + r^2 phi'^2) + gamma M m / r, q = (r, phi).")
      .def(py::init<double, double>(), arg("mass") = 1.0, arg("gm") = 1.0);

  py::class_<Force>(m, "Force", "A Lagrangian control force f_L(q, v, u).")
      .def_property_readonly("dof", &Force::dof)
      .def_property_readonly("controls", &Force::controls)
      .def("__call__", [](const Force& f, const py::handle& q, const py::handle& v, const py::handle& u) {
        const Eigen::VectorXd uu = as_vector(u, "u", f.controls());
        JointVector out;
        f.eval(VectorView(q, "q", f.dof()).map, VectorView(v, "v", f.dof()).map, uu.data(), out, nullptr, nullptr, nullptr);
        return dense(out);
      }, arg("q"), arg("v"), arg("u"), "f_L(q, v, u), (n,).");
  py::class_<JointTorques, Force>(m, "JointTorques", py::is_final(), "f = u - b * v (n controls).")
      .def(py::init([](int n, const py::handle& damping) {
             return JointTorques(n, damping.is_none() ? Eigen::VectorXd() : as_vector(damping, "damping", n));
           }),
           arg("n"), arg("damping") = py::none());
  py::class_<PolarThrust, Force>(m, "PolarThrust", py::is_final(), "f = (0, r u): thrust u along e_phi, q = (r, phi).")
      .def(py::init<>());

  py::class_<VariationalIntegrator>(m, "VariationalIntegrator", R"doc(
A forced variational integrator (Ober-Blöbaum, Junge & Marsden sec. 1.2) for a Lagrangian and an
optional Force, step h: (q_k, p_k) -> (q_{k+1}, p_{k+1}) by p_k = -D1 L_d - f_k^-,
p_{k+1} = D2 L_d + f_k^+ (eq. 1.10-1.11), Newton with the analytic Jacobian. method: 'midpoint',
'trapezoid' (order 2), 'lobatto2', 'lobatto3' (Lobatto IIIA-IIIB, order 2s - 2). Each step takes s
control samples (`samples`, at the fractions `nodes` of the step) of the force's m controls.)doc")
      .def(py::init([](const Lagrangian& L, double h, const std::string& method, const Force* force, double tol, int it) {
             return VariationalIntegrator(L, h, as_scheme(method), force, NewtonOptions{tol, it});
           }),
           arg("system"), arg("h"), arg("method") = "midpoint", arg("force") = nullptr, arg("tol") = 1e-14,
           arg("max_iterations") = 30, py::keep_alive<1, 2>(), py::keep_alive<1, 5>())
      .def_property_readonly("h", &VariationalIntegrator::h)
      .def_property_readonly("dof", &VariationalIntegrator::dof)
      .def_property_readonly("samples", &VariationalIntegrator::samples)
      .def_property_readonly("nodes", [](const VariationalIntegrator& vi) {
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(vi.nodes().data(), vi.samples()));
      })
      .def_property_readonly("weights", [](const VariationalIntegrator& vi) {
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(vi.weights().data(), vi.samples()));
      }, "Quadrature weights b_l of the nodes (sum 1), of the scheme's order.")
      .def_property_readonly("controls", &VariationalIntegrator::controls, "Controls per sample (the force's m; 0 without).")
      .def("step", [](const VariationalIntegrator& vi, const py::handle& q, const py::handle& p, const py::handle& u) {
        const int n = vi.dof();
        const Array uu = step_controls(vi, u);
        JointVector q1, p1;
        vi.step(VectorView(q, "q", n).map, VectorView(p, "p", n).map, u.is_none() ? nullptr : uu.data(), q1, p1);
        return py::make_tuple(dense(q1), dense(p1));
      }, arg("q"), arg("p"), arg("u") = py::none(), "One step: (q1, p1); u (samples, controls) for this step.")
      .def("legendre", [](const VariationalIntegrator& vi, const py::handle& q0, const py::handle& q1, const py::handle& u) {
        const int n = vi.dof();
        const Array uu = step_controls(vi, u);
        JointVector pm, pp;
        vi.legendre(VectorView(q0, "q0", n).map, VectorView(q1, "q1", n).map, u.is_none() ? nullptr : uu.data(), pm, pp);
        return py::make_tuple(dense(pm), dense(pp));
      }, arg("q0"), arg("q1"), arg("u") = py::none(),
         "Forced discrete Legendre transforms (eq. 1.10) of the step (q0, q1): (p^- = -D1 L_d - f^-, p^+ = D2 L_d + f^+);\n"
         "midpoint and trapezoid.")
      .def("legendre_jacobians", [](const VariationalIntegrator& vi, const py::handle& q0, const py::handle& q1,
                                    const py::handle& u) {
        const int n = vi.dof();
        const Array uu = step_controls(vi, u);
        LegendreDerivatives d;
        vi.legendre_derivatives(VectorView(q0, "q0", n).map, VectorView(q1, "q1", n).map, u.is_none() ? nullptr : uu.data(), d);
        return py::make_tuple(dense(d.dpm_dq0), dense(d.dpm_dq1), dense(d.dpp_dq0), dense(d.dpp_dq1),
                              Eigen::MatrixXd(d.dpm_du), Eigen::MatrixXd(d.dpp_du));
      }, arg("q0"), arg("q1"), arg("u") = py::none(),
         "Derivatives of legendre's (p^-, p^+): (dp-/dq0, dp-/dq1, dp+/dq0, dp+/dq1, dp-/du, dp+/du), u flattened\n"
         "sample-major (n, samples * controls).")
      .def("simulate", [](const VariationalIntegrator& vi, const py::handle& q0, const py::handle& p0, long N,
                          const py::handle& controls, long every, bool iterations) {
        const int n = vi.dof();
        if (N < 0) throw py::value_error("N must be >= 0");
        if (every < 1) throw py::value_error("every must be >= 1");
        const Eigen::VectorXd q = as_vector(q0, "q0", n), p = as_vector(p0, "p0", n);
        Array U;
        if (!controls.is_none()) U = checked(controls, "controls", {N, vi.samples(), vi.controls()});
        py::array_t<double> Q = new_array<double>({N / every + 1, n}), P = new_array<double>({N / every + 1, n});
        double *pq = Q.mutable_data(), *pp = P.mutable_data();
        const double* pu = controls.is_none() ? nullptr : U.data();
        long its = 0;
        {
          py::gil_scoped_release release;
          its = vi.simulate(q, p, N, pu, pq, pp, every);
        }
        if (iterations) return py::tuple(py::make_tuple(Q, P, its));
        return py::tuple(py::make_tuple(Q, P));
      }, arg("q0"), arg("p0"), arg("N"), arg("controls") = py::none(), arg("every") = 1, arg("iterations") = false,
         "N steps from (q0, p0): (q, p) at steps 0, every, 2 every, ... <= N ((N // every + 1, n) each); controls\n"
         "(N, samples, controls) or None; iterations=True adds the total Newton iterations; GIL released.");
}

}  // namespace screwkit::bind
