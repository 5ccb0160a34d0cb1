#include <algorithm>
#include <vector>

#include "convert.hpp"
#include "screwkit/ik/batch.hpp"
#include "screwkit/ik/general_6r.hpp"
#include "screwkit/lie/quaternion.hpp"

namespace screwkit::bind {

using py::arg;
using ik::ClosedFormIK;

namespace {

/// Poses are accepted with rotations orthonormal to 1e-6 (documented in screwkit.ik) and solved
/// as the rotation nearest to them (through the quaternion), which the solutions reproduce.
constexpr double kPoseTol = 1e-6;

Mat4 ik_pose(Mat4 T) {
  T.topLeftCorner<3, 3>() = lie::quat_to_matrix(lie::quat_from_matrix(T.topLeftCorner<3, 3>()));
  return T;
}

const char* family_name(ik::Family f) {
  switch (f) {
    case ik::Family::SphericalWrist: return "spherical_wrist";
    case ik::Family::ThreeParallel: return "three_parallel";
    default: return "none";
  }
}

ClosedFormIK make_solver(const Chain& c) {
  try {
    return ClosedFormIK(c);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

/// Rows kept on the stack (single pose) or per pose (batch) before falling back to the heap.
constexpr int kFewRows = 64;

ik::SolveOptions solve_options(bool limits, bool all_copies, int max_solutions) {
  if (max_solutions < 0) throw py::value_error("max_solutions must be >= 0 (0: no cap), got " + std::to_string(max_solutions));
  ik::SolveOptions opt;
  opt.limits = limits, opt.all_copies = all_copies, opt.max_solutions = max_solutions;
  return opt;
}

py::tuple solve_one(const ClosedFormIK& s, py::handle T, py::object q_ref, bool limits, bool all_copies,
                    int max_solutions, bool free_intervals) {
  const Mat4 Tm = ik_pose(as_pose(T, "T", kPoseTol));
  Eigen::VectorXd ref;
  ik::SolveOptions opt = solve_options(limits, all_copies, max_solutions);
  if (!q_ref.is_none()) {
    ref = as_vector(q_ref, "q_ref", 6);
    opt.q_ref = ref.data();
  }
  constexpr int F = ClosedFormIK::kFreePerRow;
  double few[6 * kFewRows], few_free[F * kFewRows];
  std::uint8_t few_flags[kFewRows];
  std::vector<double> many, many_free;
  std::vector<std::uint8_t> many_flags;
  double *buf = few, *fr = few_free;
  std::uint8_t* flags = few_flags;
  int k = s.solve(Tm, buf, kFewRows, opt, flags, fr);
  if (k > kFewRows) {  // many joint-limit copies: solve again into a buffer of the right size
    many.resize(6 * static_cast<size_t>(k));
    many_flags.resize(k), many_free.resize(F * static_cast<size_t>(k));
    buf = many.data(), flags = many_flags.data(), fr = many_free.data();
    k = s.solve(Tm, buf, k, opt, flags, fr);
  }
  py::array_t<double> out = new_array<double>({k, 6});
  std::copy(buf, buf + 6 * k, out.mutable_data());
  py::array_t<std::uint8_t> fl = new_array<std::uint8_t>({k});
  std::copy(flags, flags + k, fl.mutable_data());
  if (!free_intervals) return py::make_tuple(out, fl);
  py::array_t<double> fi = new_array<double>({k, F});
  std::copy(fr, fr + F * k, fi.mutable_data());
  return py::make_tuple(out, fl, fi);
}

py::tuple solve_many(const ClosedFormIK& s, py::handle Ts, int num_threads, bool limits, bool all_copies,
                     int max_solutions) {
  if (num_threads < 0) throw py::value_error("num_threads must be >= 0 (0: all cores), got " + std::to_string(num_threads));
  const ik::SolveOptions opt = solve_options(limits, all_copies, max_solutions);
  const Array A = checked(Ts, "Ts", {-1, 4, 4});
  const py::ssize_t m = A.shape(0);
  using RowMat4 = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;
  auto given = [&A](py::ssize_t i) { return Eigen::Map<const RowMat4>(A.data() + 16 * i); };
  for (py::ssize_t i = 0; i < m; ++i) rigid(given(i), "Ts", kPoseTol, i);
  auto pose_at = [&](long i) {
    Mat4 T = given(i);
    T.row(3) << 0.0, 0.0, 0.0, 1.0;
    return ik_pose(T);
  };
  // Rows are written packed into an array with room for P per pose (no temporary copies: every
  // fresh buffer costs its page faults), and the result is a view of its first rows unless most
  // of them are unused. With more than P solutions for a pose (joint-limit copies), the batch is
  // solved again into the exact size.
  int bound = s.max_solutions(limits, all_copies);
  if (max_solutions > 0) bound = std::min(bound, max_solutions);
  const py::ssize_t P = std::min(bound, kFewRows);
  py::array_t<double> out = new_array<double>({m * P, 6});
  std::vector<int> counts(m);
  long total;
  {
    py::gil_scoped_release release;
    total = ik::solve_batch_packed(s, pose_at, m, out.mutable_data(), m * P, counts.data(), opt, num_threads);
  }
  if (total < 0) {
    out = new_array<double>({-total, 6});
    py::gil_scoped_release release;
    total = ik::solve_batch_packed(s, pose_at, m, out.mutable_data(), -total, counts.data(), opt, 1);
  }
  py::array_t<py::ssize_t> pose_index = new_array<py::ssize_t>({total});
  py::ssize_t* pi = pose_index.mutable_data();
  for (py::ssize_t i = 0; i < m; ++i) pi = std::fill_n(pi, counts[i], i);
  if (2 * total >= out.shape(0))  // a view keeps the unused rows alive: only when they are few
    return py::make_tuple(py::array_t<double>({static_cast<py::ssize_t>(total), py::ssize_t{6}}, out.data(), out),
                          pose_index);
  py::array_t<double> packed = new_array<double>({total, 6});
  std::copy_n(out.data(), 6 * total, packed.mutable_data());
  return py::make_tuple(packed, pose_index);
}

}  // namespace

void bind_ik(py::module_& m) {
  py::class_<ik::Classification>(m, "Classification", "The closed-form family of a chain.")
      .def_property_readonly("family", [](const ik::Classification& c) { return family_name(c.family); },
                             "'spherical_wrist', 'three_parallel' or 'none'")
      .def_readonly("name", &ik::Classification::name)
      .def_readonly("detail", &ik::Classification::detail)
      .def_readonly("reversed", &ik::Classification::reversed,
                    "True when the family belongs to the reversed chain (tool to base): T⁻¹ is solved")
      .def("__str__", [](const ik::Classification& c) { return c.name; })
      .def("__repr__", [](const ik::Classification& c) { return "Classification('" + c.name + "')"; });

  m.def("classify", [](const Chain& c) { return ik::classify(c); }, arg("chain"),
        "The closed-form IK family of a chain (axes parallel / intersecting to 1e-9).");

  py::class_<ik::General6R>(m, "General6R", "General 6R inverse kinematics by Raghavan–Roth elimination.")
      .def(py::init([](const Chain& c, const std::string& method, py::object eliminate) {
             ik::General6RMethod m;
             if (method == "auto") m = ik::General6RMethod::Auto;
             else if (method == "determinant") m = ik::General6RMethod::Determinant;
             else if (method == "eigenvalues") m = ik::General6RMethod::Eigenvalues;
             else throw py::value_error("General6R: method must be 'auto', 'determinant' or 'eigenvalues', got '" + method + "'");
             try {
               if (eliminate.is_none()) return ik::General6R(c, m);
               const int joint = py::cast<int>(eliminate);
               for (int i = 0; i < ik::General6R::kVariants; ++i) {
                 int roles[6];
                 ik::General6R::variant_at(i).roles(roles);
                 if (roles[5] == joint) return ik::General6R(c, ik::General6R::variant_at(i), m);
               }
               throw py::value_error("General6R: eliminate must be a joint index 0 … 5, got " + std::to_string(joint));
             } catch (const std::invalid_argument& e) {
               throw py::value_error(e.what());
             }
           }),
           arg("chain"), arg("method") = "auto", arg("eliminate") = py::none(),
           "method: 'auto' (the determinant unless a survey of 19 poses shows it unable to resolve most of this "
           "chain's roots, as near a degenerate grouping; then the eigenvalues), 'determinant' (det M(θ3) as a degree-8 trigonometric polynomial, roots on the circle) or "
           "'eigenvalues' (the 24 × 24 companion / QZ eigenproblem of M(x3)). eliminate: the joint (0-based) "
           "whose angle the grouping eliminates (None: the best-conditioned regular grouping).")
      .def_property_readonly(
          "roles",
          [](const ik::General6R& g) {
            int r[6];
            g.variant().roles(r);
            return py::make_tuple(r[0], r[1], r[2], r[3], r[4], r[5]);
          },
          "The chain's joints (0-based) in the roles θ1 … θ6 of the elimination: θ3 from the determinant, "
          "θ4, θ5 from its null vector, θ1, θ2 from the linear solve, θ6 eliminated.")
      .def_property_readonly(
          "method",
          [](const ik::General6R& g) {
            return g.method() == ik::General6RMethod::Determinant ? "determinant" : "eigenvalues";
          },
          "The method in use: 'determinant' or 'eigenvalues' ('auto' resolved at construction).")
      .def(
          "solve",
          [](const ik::General6R& g, py::handle T) {
            const Mat4 Tm = ik_pose(as_pose(T, "T", kPoseTol));
            double buf[6 * 16];
            const int k = g.solve(Tm, buf, 16);
            py::array_t<double> out = new_array<double>({k, 6});
            std::copy(buf, buf + 6 * k, out.mutable_data());
            return out;
          },
          arg("T"), "All real solutions (k ≤ 16, 6), each fk-verified to 1e-10; angles in (−π, π], a prismatic joint's "
          "displacement as is.");

  py::class_<ClosedFormIK>(m, "Solver", R"doc(Closed-form inverse kinematics for one chain.

Solver(chain) raises ValueError when the chain has no closed-form family.
solve(T) returns (solutions (k, 6), flags (k,)); solve_batch(Ts) returns (solutions (K, 6),
pose_index (K,)) computed in C++ threads with the GIL released.)doc")
      .def(py::init(&make_solver), arg("chain"))
      .def_property_readonly("classification", &ClosedFormIK::classification)
      .def_property_readonly("route", &ClosedFormIK::route,
                             "What solves the chain: 'closed form', 'elimination' (General6R), 'near family' (the "
                             "closed form of a family within 1e-2, 5e-2 for a prismatic chain, Newton-polished) or 'elimination and "
                             "near family' (that "
                             "closed form, and the elimination for poses near the family's singularities: a chain "
                             "with a prismatic joint near a family, or a 6R near a spherical-wrist family whose "
                             "elimination needs its eigenvalue method).")
      .def("max_solutions", &ClosedFormIK::max_solutions, arg("limits") = true, arg("all_copies") = true,
           "Upper bound of the number of solutions of one pose.")
      .def("solve", &solve_one, arg("T"), arg("q_ref") = py::none(), arg("limits") = true, arg("all_copies") = false,
           arg("max_solutions") = 0, arg("free_intervals") = false,
           "(solutions (k, 6), flags (k,)[, free intervals (k, 4): θ4's range for wrist-singular rows, then q1's for "
           "position-singular rows, NaN else])")
      .def("solve_batch", &solve_many, arg("Ts"), arg("num_threads") = 0, arg("limits") = true,
           arg("all_copies") = false, arg("max_solutions") = 0)
      .def(
          "joints_inside",
          [](const ClosedFormIK& s, py::handle q) {
            const Eigen::VectorXd v = as_vector(q, "q", 6);
            py::array_t<bool> out = new_array<bool>({6});
            for (int j = 0; j < 6; ++j) out.mutable_data()[j] = s.joint_inside(j, v[j]);
            return out;
          },
          arg("q"), "(6,) bool: each joint inside its limits (a revolute angle: some 2π copy of it), to 1e-12.");
}

}  // namespace screwkit::bind
