#include "convert.hpp"
#include "screwkit/control/controllers.hpp"
#include "screwkit/control/trajectory.hpp"

namespace screwkit::bind {

using py::arg;
using namespace screwkit::control;

namespace {

std::vector<double> rows(const py::handle& obj, const char* name, py::ssize_t m, py::ssize_t n) {
  const Array a = checked(obj, name, {m, n});
  return std::vector<double>(a.data(), a.data() + m * n);
}

Eigen::VectorXd torque(const Controller& c, double t, const py::handle& q, const py::handle& qd) {
  return JointVector(c.torque(t, VectorView(q, "q", c.dof()).map, VectorView(qd, "qd", c.dof()).map));
}

}  // namespace

void bind_control(py::module_& m) {
  py::class_<Controller>(m, "Controller", "A joint-torque feedback law: torque(t, q, qd) -> (n,).")
      .def_property_readonly("dof", &Controller::dof)
      .def("torque", &torque, arg("t"), arg("q"), arg("qd"), "(n,) joint torques at time t and state (q, qd).");

  py::class_<JointTrajectory>(m, "JointTrajectory", R"doc(
A joint trajectory through knots (t_k, q_k, qd_k, qdd_k): piecewise quintic Hermite (C2, exact at
the knots), defined between the first and the last knot (ValueError outside).)doc")
      .def(py::init([](const py::handle& t, const py::handle& q, const py::handle& qd, const py::handle& qdd) {
             const Array ta = checked(t, "t", {-1});
             const py::ssize_t m = ta.shape(0);
             const Array qa = checked(q, "q", {m, -1});
             const py::ssize_t n = qa.shape(1);
             return JointTrajectory(std::vector<double>(ta.data(), ta.data() + m), static_cast<int>(n), rows(q, "q", m, n),
                                    rows(qd, "qd", m, n), rows(qdd, "qdd", m, n));
           }),
           arg("t"), arg("q"), arg("qd"), arg("qdd"))
      .def_static(
          "from_motion",
          [](const Chain& chain, const motion::Motion& mo, const py::handle& t, const py::handle& q_start, double min_rcond) {
            const Array ta = checked(t, "t", {-1});
            return JointTrajectory::from_motion(chain, mo, std::vector<double>(ta.data(), ta.data() + ta.shape(0)),
                                                as_vector(q_start, "q_start", chain.dof()), min_rcond);
          },
          arg("chain"), arg("motion"), arg("t"), arg("q_start"), arg("min_rcond") = kDefaultMinRcond,
          "The motion's joint path by closed-form IK at the knots t (branch nearest the previous knot, "
          "from q_start), qd = J_s^-1 q, qdd = J_s^-1 (q' - J_s' qd).")
      .def_property_readonly("dof", &JointTrajectory::dof)
      .def_property_readonly("knots", [](const JointTrajectory& tr) {
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(tr.knots().data(), static_cast<Eigen::Index>(tr.knots().size())));
      }, "(m,) knot times")
      .def("sample", [](const JointTrajectory& tr, const py::handle& ts) {
        const Array ta = checked(ts, "ts", {-1});
        const py::ssize_t m = ta.shape(0), n = tr.dof();
        py::array_t<double> Q = new_array<double>({m, n}), QD = new_array<double>({m, n}), QDD = new_array<double>({m, n});
        JointVector q, qd, qdd;
        for (py::ssize_t k = 0; k < m; ++k) {
          tr.sample(ta.data()[k], q, qd, qdd);
          for (py::ssize_t i = 0; i < n; ++i)
            Q.mutable_data()[k * n + i] = q[i], QD.mutable_data()[k * n + i] = qd[i], QDD.mutable_data()[k * n + i] = qdd[i];
        }
        return py::make_tuple(Q, QD, QDD);
      }, arg("ts"), "(q, qd, qdd), each (m, n), at the times ts.");

  py::class_<PathFollowingController, Controller>(m, "PathFollowingController", py::is_final(), R"doc(
Selig & Wu's nonlinear path-following law (eq. 35) with gravity, damping and a pose-error term:
qdd* = J_s^-1 (z_ref' + lam (z_ref - z) - J_s' qd), tau = inverse dynamics at qdd*, with z = J_s qd,
z_ref = q(t) + k_pose log(g(t) T(q)^-1). On the model, z_ref - z decays like exp(-lam t) and the pose
error like exp(-min(lam, k_pose) t). Needs 6 joints and a model with mass; ValueError near a
singularity (reciprocal condition of J_s < min_rcond) and outside the motion's range.)doc")
      .def(py::init<dynamics::Dynamics, const motion::Motion&, double, double, double>(), arg("model"), arg("motion"),
           arg("lam"), arg("k_pose") = 0.0, arg("min_rcond") = kDefaultMinRcond, py::keep_alive<1, 3>())
      .def_property_readonly("lam", &PathFollowingController::lambda)
      .def_property_readonly("k_pose", &PathFollowingController::k_pose)
      .def_property_readonly("model", &PathFollowingController::model)
      .def("errors", [](const PathFollowingController& c, double t, const py::handle& q, const py::handle& qd) {
        const PathErrors e = c.errors(t, VectorView(q, "q", 6).map, VectorView(qd, "qd", 6).map);
        return py::make_tuple(Vec6(e.velocity), Vec6(e.reference), Vec6(e.pose));
      }, arg("t"), arg("q"), arg("qd"),
         "(q - z, z_ref - z, log(g T^-1)): velocity, reference-velocity and pose errors, twists [w; v] (6,) each.");

  py::class_<ComputedTorqueController, Controller>(m, "ComputedTorqueController", py::is_final(), R"doc(
Computed-torque tracking of a JointTrajectory: tau = inverse dynamics at
qdd_d + kd (qd_d - qd) + kp (q_d - q); on the model e'' + kd e' + kp e = 0.)doc")
      .def(py::init<dynamics::Dynamics, const JointTrajectory&, double, double>(), arg("model"), arg("trajectory"),
           arg("kp"), arg("kd"), py::keep_alive<1, 3>())
      .def_property_readonly("model", &ComputedTorqueController::model);

  py::class_<OpenLoopController, Controller>(m, "OpenLoopController", py::is_final(),
                                             "Open loop: torques interpolated linearly between samples tau (m, n) at times t (m,).")
      .def(py::init([](const py::handle& t, const py::handle& tau) {
             const Array ta = checked(t, "t", {-1});
             const py::ssize_t k = ta.shape(0);
             const Array u = checked(tau, "tau", {k, -1});
             return OpenLoopController(std::vector<double>(ta.data(), ta.data() + k), static_cast<int>(u.shape(1)),
                                       std::vector<double>(u.data(), u.data() + u.size()));
           }),
           arg("t"), arg("tau"));

  m.def(
      "simulate",
      [](const dynamics::Dynamics& plant, const Controller& c, const py::handle& q0, const py::handle& qd0,
         const py::handle& ts, double dt) {
        const py::ssize_t n = plant.dof();
        const Eigen::VectorXd q = as_vector(q0, "q0", n), qd = as_vector(qd0, "qd0", n);
        const Array ta = checked(ts, "ts", {-1});
        const py::ssize_t m = ta.shape(0);
        py::array_t<double> Q = new_array<double>({m, n}), QD = new_array<double>({m, n}), TAU = new_array<double>({m, n});
        double *pq = Q.mutable_data(), *pqd = QD.mutable_data(), *pt = TAU.mutable_data();
        {
          py::gil_scoped_release release;
          simulate(plant, c, q, qd, ta.data(), static_cast<int>(m), dt, pq, pqd, pt);
        }
        return py::make_tuple(Q, QD, TAU);
      },
      arg("plant"), arg("controller"), arg("q0"), arg("qd0"), arg("ts"), arg("dt") = 1e-3,
      "Closed loop on the plant's forward dynamics by RK4 (steps <= dt landing on each ts): (q, qd, tau), each (m, n).");
}

}  // namespace screwkit::bind
