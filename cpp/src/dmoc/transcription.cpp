#include "screwkit/dmoc/transcription.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace screwkit::dmoc {

using variational::Scheme;

Transcription::Transcription(const variational::VariationalIntegrator& integrator, long N,
                             const Eigen::VectorXd& qd_start, const Eigen::VectorXd& qd_end, bool free_time)
    : vi_(integrator), N_(N), n_(integrator.dof()), sm_(integrator.samples() * integrator.controls()),
      free_time_(free_time) {
  if (integrator.scheme() != Scheme::Midpoint && integrator.scheme() != Scheme::Trapezoid)
    throw std::invalid_argument("Transcription: DMOC needs an explicit discrete Lagrangian (midpoint or trapezoid)");
  if (N < 1) throw std::invalid_argument("Transcription: N must be >= 1, got " + std::to_string(N));
  if (qd_start.size() != n_ || qd_end.size() != n_)
    throw std::invalid_argument("Transcription: the boundary velocities must have " + std::to_string(n_) + " entries");
  if (!qd_start.allFinite() || !qd_end.allFinite())
    throw std::invalid_argument("Transcription: the boundary velocities must be finite");
  qd0_ = qd_start, qdT_ = qd_end;
}

Block Transcription::block(long e_begin, long e_end) const {
  if (!(0 <= e_begin && e_begin < e_end && e_end <= N_ + 1))
    throw std::invalid_argument("Transcription::block: need 0 <= e_begin < e_end <= N + 1 = " + std::to_string(N_ + 1));
  Block b;
  b.e_begin = e_begin, b.e_end = e_end;
  b.u_begin = b.q_begin = std::max(e_begin - 1, 0L);  // equation e involves steps e − 1 and e
  b.u_end = std::min(e_end, N_);
  b.q_end = b.u_end + 1;
  return b;
}

void Transcription::check(const Block& b) const {
  const Block ok = block(b.e_begin, b.e_end);
  if (ok.q_begin != b.q_begin || ok.q_end != b.q_end || ok.u_begin != b.u_begin || ok.u_end != b.u_end)
    throw std::invalid_argument("Transcription: the block's variable ranges are not those of block(e_begin, e_end)");
}

void Transcription::evaluate(const Block& b, const double* q, const double* u, double* c, double* jac, double h) const {
  check(b);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int n = n_, sm = sm_, R = rows(b), C = cols(b);
  if (!(h >= 0.0 && std::isfinite(h))) throw std::invalid_argument("Transcription::evaluate: h must be finite and >= 0 (0: the integrator's)");
  const long q_cols = (b.q_end - b.q_begin) * n;
  Eigen::Map<Eigen::VectorXd> cv(c, R);
  cv.setZero();
  Eigen::Map<RowMajor> J(jac, jac ? R : 0, jac ? C : 0);
  if (jac) J.setZero();
  auto qk = [&](long j) { return Eigen::Map<const Eigen::VectorXd>(q + (j - b.q_begin) * n, n); };
  auto q_col = [&](long j) { return static_cast<int>((j - b.q_begin) * n); };
  auto u_col = [&](long k) { return static_cast<int>(q_cols + (k - b.u_begin) * sm); };
  auto row = [&](long e) { return static_cast<int>((e - b.e_begin) * n); };
  auto add = [&](long e, int col, const auto& M, double sign) {
    if (jac && M.cols()) J.block(row(e), col, n, M.cols()) += sign * M;
  };
  variational::LegendreDerivatives d;
  for (long k = b.u_begin; k < b.u_end; ++k) {  // step k: −p⁻_k into equation k, +p⁺_k into equation k + 1
    vi_.legendre_derivatives(qk(k), qk(k + 1), sm ? u + (k - b.u_begin) * sm : nullptr, d, h);
    if (k >= b.e_begin) {
      cv.segment(row(k), n) -= d.p_minus;
      add(k, q_col(k), d.dpm_dq0, -1.0), add(k, q_col(k + 1), d.dpm_dq1, -1.0), add(k, u_col(k), d.dpm_du, -1.0);
      if (free_time_) add(k, C - 1, d.dpm_dh, -1.0);
    }
    if (k + 1 < b.e_end) {
      cv.segment(row(k + 1), n) += d.p_plus;
      add(k + 1, q_col(k), d.dpp_dq0, 1.0), add(k + 1, q_col(k + 1), d.dpp_dq1, 1.0), add(k + 1, u_col(k), d.dpp_du, 1.0);
      if (free_time_) add(k + 1, C - 1, d.dpp_dh, 1.0);
    }
  }
  variational::LagrangianJet jet;
  if (b.e_begin == 0) {  // (2.8): D₂L(q_0, q̇⁰) − p⁻_0
    vi_.lagrangian().eval(qk(0), qd0_, jet, jac != nullptr);
    cv.head(n) += jet.Lv;
    if (jac) add(0, q_col(0), jet.Lqv.transpose(), 1.0);
  }
  if (b.e_end == N_ + 1) {  // (2.9): p⁺_{N−1} − D₂L(q_N, q̇ᵀ)
    vi_.lagrangian().eval(qk(N_), qdT_, jet, jac != nullptr);
    cv.tail(n) -= jet.Lv;
    if (jac) add(N_, q_col(N_), jet.Lqv.transpose(), -1.0);
  }
}

std::vector<std::pair<int, int>> Transcription::sparsity(const Block& b) const {
  check(b);
  const long q_cols = (b.q_end - b.q_begin) * n_;
  // p⁻_k sees the step's first control sample, p⁺_k its last (midpoint: the one sample; trapezoid:
  // u(t_k) and u(t_{k+1})): equation e = p⁺_{e−1} − p⁻_e sees sample s−1 of u_{e−1} and sample 0 of u_e
  const int m = vi_.controls(), s = vi_.samples();
  std::vector<std::pair<int, int>> nz;
  nz.reserve(static_cast<std::size_t>(rows(b)) * (3 * n_ + 2 * m + 1));
  for (long e = b.e_begin; e < b.e_end; ++e)
    for (int i = 0; i < n_; ++i) {
      const int r = static_cast<int>((e - b.e_begin) * n_ + i);
      for (long j = std::max(e - 1, 0L); j <= std::min(e + 1, N_); ++j)
        for (int l = 0; l < n_; ++l) nz.emplace_back(r, static_cast<int>((j - b.q_begin) * n_ + l));
      auto samples = [&](long k, int sample) {
        for (int l = 0; l < m; ++l) nz.emplace_back(r, static_cast<int>(q_cols + (k - b.u_begin) * sm_ + sample * m + l));
      };
      if (e >= 1) samples(e - 1, s - 1);
      if (e <= N_ - 1) samples(e, 0);
      if (free_time_) nz.emplace_back(r, cols(b) - 1);
    }
  return nz;
}

void Transcription::lagrangian_hessian(const double* q, const double* u, double h, const double* lambda,
                                       double* blocks) const {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  if (!(h >= 0.0 && std::isfinite(h))) throw std::invalid_argument("Transcription::lagrangian_hessian: h must be finite and >= 0 (0: the integrator's)");
  const int n = n_, sm = sm_, d = step_variables();
  const double h0 = h > 0.0 ? h : vi_.h();
  Eigen::VectorXd x(d), g_plus(d), g_minus(d);
  variational::LegendreDerivatives D;
  variational::LagrangianJet jet;
  // the gradient of step k's terms (and of the boundary terms it carries) in x_k
  auto gradient = [&](long k, const Eigen::VectorXd& xk, Eigen::VectorXd& g) {
    const double hk = free_time_ ? xk[d - 1] : h0;
    vi_.legendre_derivatives(xk.head(n), xk.segment(n, n), sm ? xk.data() + 2 * n : nullptr, D, hk);
    const auto lk = Eigen::Map<const Eigen::VectorXd>(lambda + k * n, n);
    const auto lk1 = Eigen::Map<const Eigen::VectorXd>(lambda + (k + 1) * n, n);
    g.head(n) = D.dpp_dq0.transpose() * lk1 - D.dpm_dq0.transpose() * lk;
    g.segment(n, n) = D.dpp_dq1.transpose() * lk1 - D.dpm_dq1.transpose() * lk;
    if (sm) g.segment(2 * n, sm) = D.dpp_du.transpose() * lk1 - D.dpm_du.transpose() * lk;
    if (free_time_) g[d - 1] = D.dpp_dh.dot(lk1) - D.dpm_dh.dot(lk);
    if (k == 0) {  // + λ_0·D₂L(q_0, q̇⁰): gradient L_qv λ_0 in q_0
      vi_.lagrangian().eval(xk.head(n), qd0_, jet, true);
      g.head(n) += jet.Lqv * lk;
    }
    if (k == N_ - 1) {  // − λ_N·D₂L(q_N, q̇ᵀ)
      vi_.lagrangian().eval(xk.segment(n, n), qdT_, jet, true);
      g.segment(n, n) -= jet.Lqv * lk1;
    }
  };
  for (long k = 0; k < N_; ++k) {
    x.head(n) = Eigen::Map<const Eigen::VectorXd>(q + k * n, n);
    x.segment(n, n) = Eigen::Map<const Eigen::VectorXd>(q + (k + 1) * n, n);
    if (sm) x.segment(2 * n, sm) = Eigen::Map<const Eigen::VectorXd>(u + k * sm, sm);
    if (free_time_) x[d - 1] = h0;
    Eigen::Map<RowMajor> H(blocks + k * d * d, d, d);
    for (int j = 0; j < d; ++j) {
      // the step h is small and positive: a step relative to it (others: relative, at least 6e-6)
      const double xj = x[j], eps = 6e-6 * ((free_time_ && j == d - 1) ? std::abs(xj) : std::max(1.0, std::abs(xj)));
      x[j] = xj + eps;
      gradient(k, x, g_plus);
      x[j] = xj - eps;
      gradient(k, x, g_minus);
      x[j] = xj;
      H.col(j) = (g_plus - g_minus) / (2.0 * eps);
    }
    H = (0.5 * (H + H.transpose())).eval();
  }
}

Eigen::VectorXd Transcription::effort_weights(const Eigen::VectorXd& R) const {
  const int m = vi_.controls(), s = vi_.samples();
  if (R.size() != 0 && R.size() != m)
    throw std::invalid_argument("Transcription::effort_weights: R must have " + std::to_string(m) + " entries");
  if (R.size() && !(R.allFinite() && (R.array() > 0.0).all()))
    throw std::invalid_argument("Transcription::effort_weights: R must be finite and positive");
  Eigen::VectorXd w(N_ * sm_);
  for (long k = 0; k < N_; ++k)
    for (int l = 0; l < s; ++l)
      for (int j = 0; j < m; ++j) w[k * sm_ + l * m + j] = vi_.h() * vi_.weights()[l] * (R.size() ? R[j] : 1.0);
  return w;
}

}  // namespace screwkit::dmoc
