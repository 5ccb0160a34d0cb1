#include "convert.hpp"
#include "screwkit/dmoc/transcription.hpp"

namespace screwkit::bind {

using py::arg;
using namespace screwkit::dmoc;

void bind_dmoc(py::module_& m) {
  py::class_<Block>(m, "Block", "Equations [e_begin, e_end) and their variables q[q_begin:q_end], u[u_begin:u_end].")
      .def_readonly("e_begin", &Block::e_begin)
      .def_readonly("e_end", &Block::e_end)
      .def_readonly("q_begin", &Block::q_begin)
      .def_readonly("q_end", &Block::q_end)
      .def_readonly("u_begin", &Block::u_begin)
      .def_readonly("u_end", &Block::u_end);
  py::class_<Transcription>(m, "Transcription", R"doc(
Problem 2.5 (Ober-Blöbaum, Junge & Marsden) for a midpoint or trapezoid VariationalIntegrator with a
force: variables z = [q_0 .. q_N, u_0 .. u_{N-1}] (u_k: samples * controls, sample-major), equations
c_e = p+_{e-1} - p-_e for e = 0 .. N (n rows each) with p+_{-1} = D2 L(q_0, qd0) (2.8), p-_N =
D2 L(q_N, qdT) (2.9) and the forced discrete Euler-Lagrange equations (2.10d) between.)doc")
      .def(py::init([](const variational::VariationalIntegrator& vi, long N, const py::handle& qd0, const py::handle& qdT,
                       bool free_time) {
             return Transcription(vi, N, as_vector(qd0, "qd0", vi.dof()), as_vector(qdT, "qdT", vi.dof()), free_time);
           }),
           arg("integrator"), arg("N"), arg("qd0"), arg("qdT"), arg("free_time") = false, py::keep_alive<1, 2>())
      .def_property_readonly("free_time", &Transcription::free_time)
      .def_property_readonly("dof", &Transcription::dof)
      .def_property_readonly("steps", &Transcription::steps)
      .def_property_readonly("step_controls", &Transcription::step_controls)
      .def_property_readonly("num_variables", &Transcription::num_variables)
      .def_property_readonly("num_equations", &Transcription::num_equations)
      .def("block", &Transcription::block, arg("e_begin"), arg("e_end"), "The equations [e_begin, e_end) and their variables.")
      .def("shape", [](const Transcription& t, const Block& b) { return py::make_tuple(t.rows(b), t.cols(b)); }, arg("block"),
           "(rows, columns) of the block's Jacobian.")
      .def("evaluate", [](const Transcription& t, const Block& b, const py::handle& x, bool jacobian) {
        const int R = t.rows(b), C = t.cols(b);
        const Array xs = checked(x, "x", {C});
        const double* q = xs.data();
        const double* u = q + (b.q_end - b.q_begin) * t.dof();
        const double h = t.free_time() ? xs.data()[C - 1] : 0.0;
        if (t.free_time() && !(h > 0.0)) throw py::value_error("the step h (the last entry of x) must be > 0");
        py::array_t<double> c = new_array<double>({R});
        if (!jacobian) {
          t.evaluate(b, q, u, c.mutable_data(), nullptr, h);
          return py::object(std::move(c));
        }
        py::array_t<double> J = new_array<double>({R, C});
        t.evaluate(b, q, u, c.mutable_data(), J.mutable_data(), h);
        return py::object(py::make_tuple(c, J));
      }, arg("block"), arg("x"), arg("jacobian") = false,
         "Residuals c (rows,) of the block from its variables x = [q[q_begin:q_end].ravel(), u[u_begin:u_end].ravel()]\n"
         "(and h last, when the time is free); jacobian=True: (c, dc/dx (rows, columns), dense).")
      .def("sparsity", [](const Transcription& t, const Block& b) {
        const auto nz = t.sparsity(b);
        py::array_t<long> out({static_cast<py::ssize_t>(nz.size()), py::ssize_t{2}});
        auto o = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < nz.size(); ++i) o(i, 0) = nz[i].first, o(i, 1) = nz[i].second;
        return out;
      }, arg("block"), "The structural nonzeros (row, column) of the block's Jacobian, (k, 2).")
      .def_property_readonly("step_variables", &Transcription::step_variables)
      .def("lagrangian_hessian", [](const Transcription& t, const py::handle& q, const py::handle& u, double h,
                                    const py::handle& lam) {
        const long N = t.steps();
        const Array qs = checked(q, "q", {N + 1, t.dof()}), ls = checked(lam, "lam", {N + 1, t.dof()});
        const Array us = t.step_controls() ? checked(u, "u", {N, t.step_controls()}) : Array();
        if (!(h >= 0.0)) throw py::value_error("h must be >= 0 (0: the integrator's step)");
        const int d = t.step_variables();
        py::array_t<double> out = new_array<double>({N, d, d});
        double* o = out.mutable_data();
        {
          py::gil_scoped_release release;
          t.lagrangian_hessian(qs.data(), t.step_controls() ? us.data() : nullptr, h, ls.data(), o);
        }
        return out;
      }, arg("q"), arg("u"), arg("h"), arg("lam"),
         "Hessian of lam . c as N step blocks (N, d, d) in x_k = (q_k, q_{k+1}, u_k[, h]) (central differences of the\n"
         "analytic gradients); q (N+1, n), u (N, samples * controls), lam (N+1, n), h: the step (0: the integrator's).")
      .def("effort_weights", [](const Transcription& t, const py::handle& R) {
        return t.effort_weights(R.is_none() ? Eigen::VectorXd() : as_vector(R, "R", t.integrator().controls()));
      }, arg("R") = py::none(),
         "w with sum_i w_i u_i^2 = the scheme's quadrature of the effort int sum_j R_j u_j^2 dt, (N * samples * controls,).");
}

}  // namespace screwkit::bind
