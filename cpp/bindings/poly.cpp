#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "convert.hpp"
#include "screwkit/poly/elimination.hpp"
#include "screwkit/poly/homotopy.hpp"
#include "screwkit/poly/roots.hpp"

namespace screwkit::bind {

using py::arg;

namespace {

using ArrayC = py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>;

/// A finite 2-D float64 array (any shape) as an Eigen matrix.
Eigen::MatrixXd as_matrix(const py::handle& obj, const char* name) {
  const Array a = checked(obj, name, {-1, -1});
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(a.data(), a.shape(0),
                                                                                                  a.shape(1));
}

template <class F>
auto value_errors(F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace

void bind_poly(py::module_& m) {
  m.def(
      "trig_real_roots",
      [](py::handle a_obj, py::handle b_obj, double imag_tol) {
        const Array a = checked(a_obj, "a", {-1}), b = checked(b_obj, "b", {-1});
        const int n = static_cast<int>(b.shape(0));
        if (n < 1 || n > 16 || a.shape(0) != n + 1)
          throw py::value_error("trig_real_roots: a must have n + 1 and b n entries (the cos and sin coefficients), 1 <= n <= 16; got " +
                                std::to_string(a.shape(0)) + " and " + std::to_string(b.shape(0)));
        if (!(imag_tol >= 0.0) || !std::isfinite(imag_tol))
          throw py::value_error("trig_real_roots: imag_tol must be a finite number >= 0");
        double bb[17] = {0.0}, roots[32];
        bool dbl[32];
        std::copy(b.data(), b.data() + n, bb + 1);
        bool unresolved = false;
        const int k = poly::trig_real_roots(a.data(), bb, n, roots, imag_tol, dbl, &unresolved);
        py::array_t<double> r = new_array<double>({k});
        py::array_t<bool> d = new_array<bool>({k});
        std::copy(roots, roots + k, r.mutable_data());
        std::copy(dbl, dbl + k, d.mutable_data());
        return py::make_tuple(r, d, unresolved);
      },
      arg("a"), arg("b"), arg("imag_tol") = 1e-6,
      "Real roots in [0, 2π) of a[0] + Σ a[k] cos kθ + b[k−1] sin kθ: (roots, double_root flags, unresolved).");
  m.def(
      "sylvester_resultant",
      [](py::handle p, py::handle q) {
        const Eigen::MatrixXd P = as_matrix(p, "p"), Q = as_matrix(q, "q");
        const Eigen::VectorXd r = value_errors([&] { return poly::sylvester_resultant(P, Q); });
        py::array_t<double> out = new_array<double>({r.size()});
        std::copy(r.data(), r.data() + r.size(), out.mutable_data());
        return out;
      },
      arg("p"), arg("q"),
      "Res_y(P, Q)(x) for P(x, y) = sum p[i, j] x^i y^j: coefficients in increasing powers of x.");
  m.def(
      "sylvester_matrix",
      [](const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
        return value_errors([&] { return poly::sylvester_matrix(a, b); });
      },
      arg("a"), arg("b"), "The Sylvester matrix of a(y), b(y) (coefficients in increasing powers).");
  m.def(
      "matrix_polynomial_eigen",
      [](const std::vector<py::handle>& mats, double inf_tol) {
        std::vector<Eigen::MatrixXd> M;
        for (size_t k = 0; k < mats.size(); ++k) M.push_back(as_matrix(mats[k], ("M[" + std::to_string(k) + "]").c_str()));
        const poly::MatrixPolynomialEigen e = value_errors([&] { return poly::matrix_polynomial_eigen(M, inf_tol); });
        return py::make_tuple(e.values, e.vectors, e.infinite);
      },
      arg("M"), arg("inf_tol") = 1e-12,
      "(values, vectors, n_infinite) of (M[0] + x M[1] + ... + x^d M[d]) v = 0.");
  m.def(
      "solve_homotopy",
      [](const std::vector<std::pair<py::handle, py::handle>>& system, std::uint64_t seed, double tol,
         double infinity_tol, const std::string& start) {
        std::vector<poly::Polynomial> F;
        const py::ssize_t n = static_cast<py::ssize_t>(system.size());
        for (py::ssize_t i = 0; i < n; ++i) {
          const std::string label = "system[" + std::to_string(i) + "]";
          const ArrayC c = ArrayC::ensure(system[i].first);
          const Array e = checked(system[i].second, (label + " exponents").c_str(), {-1, n});
          if (!c || c.ndim() != 1 || c.shape(0) != e.shape(0))
            throw py::value_error(label + ": coefficients must be a (T,) array matching the (T, n) exponents");
          poly::Polynomial f{Eigen::Map<const Eigen::VectorXcd>(c.data(), c.shape(0)), Eigen::MatrixXi(e.shape(0), n)};
          for (py::ssize_t t = 0; t < e.shape(0); ++t)
            for (py::ssize_t j = 0; j < n; ++j) {
              const double v = e.data()[t * n + j];
              if (v != std::floor(v)) throw py::value_error(label + ": exponents must be integers");
              f.exps(t, j) = static_cast<int>(v);
            }
          F.push_back(std::move(f));
        }
        poly::HomotopyOptions opt;
        if (start == "total_degree") opt.start = poly::HomotopyStart::TotalDegree;
        else if (start == "product") opt.start = poly::HomotopyStart::Product;
        else throw py::value_error("start must be 'total_degree' or 'product', got '" + start + "'");
        opt.seed = seed;
        opt.tol = tol;
        opt.infinity_tol = infinity_tol;
        poly::HomotopyResult r;
        {
          py::gil_scoped_release release;
          r = value_errors([&] { return poly::solve_homotopy(F, opt); });
        }
        std::vector<int> ends;
        for (const poly::PathEnd e : r.ends) ends.push_back(static_cast<int>(e));
        return py::make_tuple(Eigen::MatrixXcd(r.solutions.transpose()), ends, r.residuals, r.steps);
      },
      arg("system"), arg("seed") = 1, arg("tol") = 1e-10, arg("infinity_tol") = 1e-8, arg("start") = "total_degree",
      "Homotopy from a total-degree or product start system: (endpoints (paths, n), ends (0 finite, 1 infinity, "
      "2 failed), residuals, steps).");
}

}  // namespace screwkit::bind
