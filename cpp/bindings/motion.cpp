#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "convert.hpp"
#include "screwkit/motion/curve.hpp"
#include "screwkit/motion/frames.hpp"
#include "screwkit/motion/path_ik.hpp"
#include "screwkit/motion/projection.hpp"

namespace screwkit::bind {

using py::arg;

namespace {

/// (m, 5, 3): p, ṗ, p̈, p⃛, p⁗ at each t (the GIL released while evaluating).
py::array_t<double> jets(const motion::Curve& c, const py::handle& ts_obj) {
  const Array ts = checked(ts_obj, "ts", {-1});
  const py::ssize_t m = ts.shape(0);
  py::array_t<double> out({m, py::ssize_t(5), py::ssize_t(3)});
  double* o = out.mutable_data();
  const double* t = ts.data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < m; ++k) {
      const motion::CurveJet j = c.jet(t[k]);
      const Vec3* v[5] = {&j.p, &j.d1, &j.d2, &j.d3, &j.d4};
      for (int r = 0; r < 5; ++r)
        for (int i = 0; i < 3; ++i) o[15 * k + 3 * r + i] = (*v[r])[i];
    }
  }
  return out;
}

/// (m, 3): v, κ, τ at each t.
py::array_t<double> frenet(const motion::Curve& c, const py::handle& ts_obj) {
  const Array ts = checked(ts_obj, "ts", {-1});
  const py::ssize_t m = ts.shape(0);
  py::array_t<double> out({m, py::ssize_t(3)});
  double* o = out.mutable_data();
  for (py::ssize_t k = 0; k < m; ++k) {
    const motion::FrenetScalars f = motion::frenet_scalars(c.jet(ts.data()[k]));
    o[3 * k] = f.v, o[3 * k + 1] = f.kappa, o[3 * k + 2] = f.tau;
  }
  return out;
}

/// (poses (m, 4, 4), twists (m, 6), twist derivatives (m, 6)) of a motion at each t.
template <class Motion>
py::tuple samples(const Motion& mo, const py::handle& ts_obj) {
  const Array ts = checked(ts_obj, "ts", {-1});
  const py::ssize_t m = ts.shape(0);
  py::array_t<double> G({m, py::ssize_t(4), py::ssize_t(4)}), Q({m, py::ssize_t(6)}), Qd({m, py::ssize_t(6)});
  for (py::ssize_t k = 0; k < m; ++k) {
    const motion::MotionSample s = mo.sample(ts.data()[k]);
    for (int r = 0; r < 4; ++r)
      for (int col = 0; col < 4; ++col) G.mutable_data()[16 * k + 4 * r + col] = s.g(r, col);
    for (int i = 0; i < 6; ++i) Q.mutable_data()[6 * k + i] = s.q[i], Qd.mutable_data()[6 * k + i] = s.q_dot[i];
  }
  return py::make_tuple(G, Q, Qd);
}

motion::Basis as_basis(const std::string& b) {
  if (b == "bernstein") return motion::Basis::Bernstein;
  if (b == "bspline") return motion::Basis::BSpline;
  if (b == "lagrange") return motion::Basis::Lagrange;
  throw py::value_error("basis must be 'bernstein', 'bspline' or 'lagrange', got '" + b + "'");
}

std::vector<Mat4> as_poses(const py::handle& obj) {
  const Array P = checked(obj, "poses", {-1, 4, 4});
  std::vector<Mat4> out;
  for (py::ssize_t k = 0; k < P.shape(0); ++k)
    out.push_back(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(P.data() + 16 * k));
  return out;
}

}  // namespace

void bind_motion(py::module_& m) {
  py::class_<motion::Curve>(m, "Curve", "A parametrised space curve p(t) on [t_begin, t_end].")
      .def_property_readonly("t_begin", &motion::Curve::t_begin)
      .def_property_readonly("t_end", &motion::Curve::t_end)
      .def("jets", &jets, arg("ts"), "(m, 5, 3): p and its first four derivatives at each t.")
      .def("frenet_scalars", &frenet, arg("ts"),
           "(m, 3): arc-length speed v = |p'|, curvature k = |p' x p''| / v^3, torsion t = (p' x p'').p''' / |p' x p''|^2 "
           "(0 where p' x p'' = 0).");
  py::class_<motion::PiecewisePolynomial, motion::Curve>(m, "PiecewisePolynomial", py::is_final(),
                                                         "p(t) = sum_i c_ki (t - b_k)^i on [b_k, b_k+1].")
      .def(py::init([](const py::handle& breaks, const py::handle& coeffs) {
             const Array b = checked(breaks, "breaks", {-1});
             const Array c = checked(coeffs, "coeffs", {b.shape(0) - 1, 3, -1});
             std::vector<motion::PiecewisePolynomial::Coeffs> blocks;
             const py::ssize_t n = c.shape(2);
             for (py::ssize_t k = 0; k < c.shape(0); ++k) {
               motion::PiecewisePolynomial::Coeffs B(3, n);
               for (int i = 0; i < 3; ++i)
                 for (py::ssize_t j = 0; j < n; ++j) B(i, j) = c.data()[(k * 3 + i) * n + j];
               blocks.push_back(B);
             }
             return motion::PiecewisePolynomial(std::vector<double>(b.data(), b.data() + b.shape(0)), blocks);
           }),
           arg("breaks"), arg("coeffs"))
      .def_property_readonly("breaks", [](const motion::PiecewisePolynomial& p) { return p.breaks(); })
      .def_property_readonly("coeffs", [](const motion::PiecewisePolynomial& p) {
        const auto& C = p.coeffs();
        const py::ssize_t n = C.front().cols();
        py::array_t<double> out({py::ssize_t(C.size()), py::ssize_t(3), n});
        for (std::size_t k = 0; k < C.size(); ++k)
          for (int i = 0; i < 3; ++i)
            for (py::ssize_t j = 0; j < n; ++j)
              out.mutable_data()[(k * 3 + i) * n + j] = j < C[k].cols() ? C[k](i, j) : 0.0;
        return out;
      });
  m.def(
      "cubic_spline",
      [](const py::handle& points, const py::handle& t, const std::string& end, const py::handle& d_begin,
         const py::handle& d_end) {
        const Array P = checked(points, "points", {-1, 3});
        const Array T = checked(t, "t", {P.shape(0)});
        std::vector<Vec3> pts;
        for (py::ssize_t k = 0; k < P.shape(0); ++k) pts.emplace_back(P.data()[3 * k], P.data()[3 * k + 1], P.data()[3 * k + 2]);
        motion::SplineEnd e;
        if (end == "natural") e = motion::SplineEnd::Natural;
        else if (end == "clamped") e = motion::SplineEnd::Clamped;
        else throw py::value_error("end must be 'natural' or 'clamped', got '" + end + "'");
        const Vec3 d0 = e == motion::SplineEnd::Clamped ? as_vec3(d_begin, "d_begin") : Vec3::Zero();
        const Vec3 d1 = e == motion::SplineEnd::Clamped ? as_vec3(d_end, "d_end") : Vec3::Zero();
        return motion::cubic_spline(std::vector<double>(T.data(), T.data() + T.shape(0)), pts, e, d0, d1);
      },
      arg("points"), arg("t"), arg("end") = "natural", arg("d_begin") = py::none(), arg("d_end") = py::none(),
      "The C2 cubic spline through points (m, 3) at parameters t (m,).");
  py::class_<motion::Motion>(m, "Motion", "A rigid motion: sample(ts) -> (poses, twists, twist derivatives).")
      .def_property_readonly("t_begin", &motion::Motion::t_begin)
      .def_property_readonly("t_end", &motion::Motion::t_end)
      .def("sample", &samples<motion::Motion>, arg("ts"),
           "(poses (m, 4, 4), twists [w; v] = g' g^-1 (m, 6), their derivatives (m, 6)).");
  py::class_<motion::FrenetMotion, motion::Motion>(m, "FrenetMotion", py::is_final(), "Frenet-Serret motion R = [t n b] along a curve.")
      .def(py::init<const motion::Curve&>(), arg("curve"), py::keep_alive<1, 2>())
      .def("sample", &samples<motion::FrenetMotion>, arg("ts"),
           "(poses (m, 4, 4), twists [w; v] = g' g^-1 (m, 6), their derivatives (m, 6)); ValueError naming t where "
           "the curvature is 0.");
  py::class_<motion::BishopMotion, motion::Motion>(m, "BishopMotion", py::is_final(), "Bishop (rotation-minimising) motion R = [t n1 n2].")
      .def(py::init([](const motion::Curve& c, const py::handle& normal0, double tol) {
             const Vec3 n0 = normal0.is_none() ? motion::default_normal(c, c.t_begin()) : as_vec3(normal0, "normal0");
             return motion::BishopMotion(c, n0, tol);
           }),
           arg("curve"), arg("normal0") = py::none(), arg("tol") = 1e-13, py::keep_alive<1, 2>())
      .def("sample", &samples<motion::BishopMotion>, arg("ts"),
           "(poses (m, 4, 4), twists [w; v] = g' g^-1 (m, 6), their derivatives (m, 6)).")
      .def_property_readonly("knots", &motion::BishopMotion::knots)
      .def_property_readonly("normals", [](const motion::BishopMotion& b) {
        py::array_t<double> out({py::ssize_t(b.normals().size()), py::ssize_t(3)});
        for (std::size_t k = 0; k < b.normals().size(); ++k)
          for (int i = 0; i < 3; ++i) out.mutable_data()[3 * k + i] = b.normals()[k][i];
        return out;
      });
  m.def(
      "follow_path",
      [](const Chain& chain, const motion::Motion& mo, const py::handle& theta0, const py::handle& ts_obj, double rtol,
         double atol, double min_sigma, double gain, int order) {
        const Eigen::VectorXd q0 = as_vector(theta0, "theta0", chain.dof());
        const Array ts = checked(ts_obj, "ts", {-1});
        motion::PathIKOptions o;
        o.rtol = rtol, o.atol = atol, o.min_sigma = min_sigma, o.gain = gain, o.order = order;
        py::array_t<double> out({ts.shape(0), py::ssize_t(chain.dof())});
        double* dst = out.mutable_data();
        {
          py::gil_scoped_release release;
          motion::follow_path(chain, mo, q0.data(), ts.data(), static_cast<int>(ts.shape(0)), dst, o);
        }
        return out;
      },
      arg("chain"), arg("motion"), arg("theta0"), arg("ts"), arg("rtol") = 1e-10, arg("atol") = 1e-12,
      arg("min_sigma") = 1e-4, arg("gain") = 0.0, arg("order") = 1,
      "Path-following IK (Selig & Wu eq. 24): theta (m, 6) at ts from theta0 at ts[0], theta' = J_s^-1 (q + gain "
      "log(g T^-1)), Dormand-Prince 5(4).");
  py::class_<motion::ProjectedMotion, motion::Motion>(
      m, "ProjectedMotion", py::is_final(),
      "Projection interpolation (Selig & Wu VI), t in [0, 1]: Belta-Kumar R = polar(M W), d = T; from_points: "
      "Hofer-Pottmann-Ravani's least-squares fit of interpolated body points.")
      .def(py::init([](const py::handle& poses, const std::string& basis, const py::handle& W) {
             return motion::ProjectedMotion(as_poses(poses), as_basis(basis), W.is_none() ? Mat3::Identity() : as_mat3(W, "W"));
           }),
           arg("poses"), arg("basis") = "bernstein", arg("W") = py::none())
      .def_static(
          "from_points",
          [](const py::handle& poses, const std::string& basis, const py::handle& points) {
            const Array A = checked(points, "points", {-1, 3});
            std::vector<Vec3> pts;
            for (py::ssize_t k = 0; k < A.shape(0); ++k) pts.emplace_back(A.data()[3 * k], A.data()[3 * k + 1], A.data()[3 * k + 2]);
            return motion::ProjectedMotion::from_points(as_poses(poses), as_basis(basis), pts);
          },
          arg("poses"), arg("basis"), arg("points"))
      .def_property_readonly("W", [](const motion::ProjectedMotion& p) { return Mat3(p.W()); })
      .def_property_readonly("centre", [](const motion::ProjectedMotion& p) { return Vec3(p.centre()); });
  py::class_<motion::Helix, motion::Curve>(m, "Helix", py::is_final(),
                                          "p(t) = R (r cos t, r sin t, h t) + o about the z axis of frame (R, o).")
      .def(py::init([](double r, double h, double t0, double t1, const py::handle& frame) {
             return motion::Helix(r, h, t0, t1, frame.is_none() ? Mat4::Identity() : as_pose(frame, "frame"));
           }),
           arg("radius"), arg("pitch"), arg("t_begin"), arg("t_end"), arg("frame") = py::none())
      .def_property_readonly("radius", &motion::Helix::radius)
      .def_property_readonly("pitch", &motion::Helix::pitch)
      .def_property_readonly("frame", [](const motion::Helix& h) { return Mat4(h.frame()); });
}

}  // namespace screwkit::bind
