// Forced discrete variational integrators (Ober-Blöbaum, Junge & Marsden §1.2): discrete
// Lagrangians L_d(q_k, q_{k+1}) ≈ ∫ L dt, discrete forces f_k^± from a continuous control force
// with s control samples per step, and the position–momentum step (q_k, p_k) ↦ (q_{k+1}, p_{k+1})
// of the forced discrete Legendre transforms (eq. 1.10–1.11):
//   p_k = −D₁L_d(q_k, q_{k+1}) − f_k⁻,   p_{k+1} = D₂L_d(q_k, q_{k+1}) + f_k⁺.
#pragma once

#include <vector>

#include "screwkit/types.hpp"
#include "screwkit/variational/lagrangian.hpp"

namespace screwkit::variational {

/// n×m control-derivative matrix (m ≤ kMaxDof controls) held on the stack.
using ControlMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
/// n × s·m derivative of a step's momenta in its control samples (s ≤ 2 explicit-L_d samples), on the stack.
using StepControlMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, 2 * kMaxDof>;

/// A Lagrangian control force f_L(q, v, u) ∈ T*Q: generalised forces (n) from m controls u, with
/// its derivatives (for Newton and for DMOC's Jacobians).
class Force {
 public:
  virtual ~Force() = default;
  virtual int dof() const noexcept = 0;
  virtual int controls() const noexcept = 0;
  /// f at (q, v, u); the derivatives ∂f/∂q, ∂f/∂v (n×n) and ∂f/∂u (n×m) into the non-null pointers.
  virtual void eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                    const double* u, JointVector& f, JointMatrix* f_q, JointMatrix* f_v, ControlMatrix* f_u) const = 0;
};

/// Joint torques f = u − b ∘ v (m = n controls; b a viscous damping, default 0).
class JointTorques : public Force {
 public:
  explicit JointTorques(int n, const Eigen::VectorXd& damping = Eigen::VectorXd());
  int dof() const noexcept override { return n_; }
  int controls() const noexcept override { return n_; }
  void eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, const double* u,
            JointVector& f, JointMatrix* f_q, JointMatrix* f_v, ControlMatrix* f_u) const override;

 private:
  int n_;
  Eigen::VectorXd b_;
};

/// A thrust u along the direction of motion of φ in polar coordinates q = (r, φ): f = (0, r u)
/// (one control; the force u e_φ does virtual work u r δφ).
class PolarThrust : public Force {
 public:
  int dof() const noexcept override { return 2; }
  int controls() const noexcept override { return 1; }
  void eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, const double* u,
            JointVector& f, JointMatrix* f_q, JointMatrix* f_v, ControlMatrix* f_u) const override;
};

/// A step's forced discrete Legendre transforms p⁻, p⁺ (eq. 1.10) and their derivatives in the
/// step's configurations, its control samples (n × s·m, sample-major) and the step length h.
struct LegendreDerivatives {
  JointVector p_minus, p_plus;
  JointMatrix dpm_dq0, dpm_dq1, dpp_dq0, dpp_dq1;
  StepControlMatrix dpm_du, dpp_du;
  JointVector dpm_dh, dpp_dh;
};

/// The discrete Lagrangian and its discrete forces.
enum class Scheme {
  Midpoint,   ///< L_d = h L((q0 + q1)/2, (q1 − q0)/h); f± = (h/2) f_L at the midpoint (s = 1, c = ½); order 2
  Trapezoid,  ///< L_d = (h/2) [L(q0, v) + L(q1, v)], v = (q1 − q0)/h; f⁻ = (h/2) f_L(q0, v, u₁), f⁺ = (h/2) f_L(q1, v, u₂) (s = 2, c = 0, 1); order 2
  Lobatto2,   ///< Lobatto IIIA–IIIB, 2 stages (c = 0, 1): the symplectic partitioned RK of a Galerkin L_d; order 2
  Lobatto3,   ///< Lobatto IIIA–IIIB, 3 stages (c = 0, ½, 1); order 4 (= 2s − 2)
};

/// Newton's method for the implicit step: stop when |residual|_∞ ≤ tol × (the size of the
/// momenta it balances) or after max_iterations (then the step throws, naming its index).
struct NewtonOptions {
  double tol = 1e-14;
  int max_iterations = 30;
};

/// A forced variational integrator for one Lagrangian (and optional force), step h. Keeps
/// references to `lagrangian` and `force`, which must outlive it. Midpoint and trapezoid steps
/// allocate nothing; a Lobatto step allocates its n·s stage system once. A chain's joint damping
/// is a force: pass JointTorques(n, chain.damping()).
class VariationalIntegrator {
 public:
  VariationalIntegrator(const Lagrangian& lagrangian, double h, Scheme scheme, const Force* force = nullptr,
                        NewtonOptions options = {});
  int dof() const noexcept { return L_.dof(); }
  double h() const noexcept { return h_; }
  Scheme scheme() const noexcept { return scheme_; }
  /// Control samples per step (s) and their nodes c_l ∈ [0, 1] within the step.
  int samples() const noexcept { return static_cast<int>(nodes_.size()); }
  const std::vector<double>& nodes() const noexcept { return nodes_; }
  /// The quadrature weights b_l of those nodes (Σ b_l = 1): ∫₀ʰ g dt ≈ h Σ b_l g(c_l h), of the scheme's order.
  const std::vector<double>& weights() const noexcept { return weights_; }
  const Lagrangian& lagrangian() const noexcept { return L_; }
  /// Controls per sample (the force's m; 0 without a force).
  int controls() const noexcept { return force_ ? force_->controls() : 0; }

  /// One step (q0, p0) ↦ (q1, p1) with this step's control samples u (s rows of m; ignored
  /// without a force); `v_guess` (n, optional) starts Newton (default: v from p0). Returns the
  /// Newton iterations used. Throws std::domain_error naming `index` when Newton does not converge.
  int step(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& p0, const double* u,
           JointVector& q1, JointVector& p1, long index = 0, const JointVector* v_guess = nullptr) const;
  /// The forced discrete Legendre transforms (eq. 1.10) of a step (q0, q1) with controls u (s rows of
  /// m): p⁻ = −D₁L_d(q0, q1) − f⁻ and p⁺ = D₂L_d(q0, q1) + f⁺. A trajectory solves the forced discrete
  /// Euler–Lagrange equations (1.9) iff p⁺ of each step equals p⁻ of the next. Midpoint and
  /// trapezoid (whose L_d are explicit); throws std::invalid_argument for the Lobatto schemes.
  void legendre(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& q1, const double* u,
                JointVector& p_minus, JointVector& p_plus) const;
  /// legendre()'s p⁻ and p⁺ of the step (q0, q1) with controls u, taken with step `h` (0: the
  /// integrator's own; DMOC with a free final time varies it), and their derivatives in q0, q1,
  /// the controls and h: the blocks of DMOC's constraint Jacobians. Allocates nothing.
  void legendre_derivatives(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& q1,
                            const double* u, LegendreDerivatives& out, double h = 0.0) const;
  /// N steps from (q0, p0), writing q_k and p_k for k = 0, every, 2·every, … ≤ N (N / every + 1
  /// rows of n each) to Q and P; `controls` holds N·s·m values (step-major; null: zero controls).
  /// Returns the total Newton iterations.
  long simulate(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& p0, long N,
                const double* controls, double* Q, double* P, long every = 1) const;

 private:
  int step_dl(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& p0, const double* u,
              JointVector& q1, JointVector& p1, long index, const JointVector& v0) const;
  int step_prk(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& p0, const double* u,
               JointVector& q1, JointVector& p1, long index, const JointVector& v0) const;
  void force(const JointVector& q, const JointVector& v, const double* u, JointVector& f, JointMatrix* fq,
             JointMatrix* fv) const;
  const Lagrangian& L_;
  const Force* force_;
  double h_;
  Scheme scheme_;
  NewtonOptions opt_;
  std::vector<double> nodes_, weights_;
  int s_ = 0;                   // Lobatto stages
  double a_[3][3] = {}, abar_[3][3] = {};
};

}  // namespace screwkit::variational
