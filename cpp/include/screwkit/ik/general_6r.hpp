// Inverse kinematics of a general 6R chain by Raghavan–Roth elimination (Roth's slides; the
// determinant solved on the circle, or Manocha–Canny's eigenvalue form): all real solutions, up to 16.
#pragma once

#include <Eigen/Core>

#include "screwkit/kinematics/chain.hpp"

namespace screwkit::ik {

/// How General6R finds θ3 from the 12 × 12 matrix polynomial M (both then share the rest).
enum class General6RMethod {
  Auto,         ///< Determinant, unless a survey of poses shows it unable to resolve most of this chain's roots
  Determinant,  ///< det M(θ3) as a degree-8 trigonometric polynomial, interpolated and solved on the circle
  Eigenvalues,  ///< the 24 × 24 companion (or, M2 ill-conditioned, QZ) eigenvalues of M(x3), x3 = tan(θ3'/2)
};

/// Which joints the elimination groups (a Raghavan–Roth variant). The closure of the loop
/// Rz(θ1) K1 Rz(θ2) K2 … Rz(θ6) K6 = I (K_i the links in joint frames, K6 = G7 T⁻¹ G1 the one
/// holding the pose) holds for any cyclic start and, on the reversed chain, for either direction;
/// started at joint `first` (0, 4 or 5, 0-based along the direction) the joints fall in the roles
/// below with the pose's link outside the fitted left side, so the left side is fitted once per chain.
struct General6RVariant {
  bool reversed = false;  ///< the loop taken from the tool to the base (joints 6 … 1, pose T⁻¹)
  int first = 0;          ///< 0, 4 or 5: the joint (0-based, along the direction) taken as "θ1"
  /// The chain's joints (0-based) in the roles θ1 … θ6 of the equations (θ6 eliminated, θ3 the root).
  void roles(int* joint) const noexcept {
    for (int k = 0; k < 6; ++k) {
      const int i = (first + k) % 6;
      joint[k] = reversed ? 5 - i : i;
    }
  }
};

/// General 6R inverse kinematics. With joint frames F_i (z along axis i at home), the chain is
/// T = G1 Rz(θ1) G2 Rz(θ2) … G6 Rz(θ6) G7, so Rz(θ3) G4 Rz(θ4) G5 Rz(θ5) G6 = G3⁻¹ Rz(−θ2) G2⁻¹
/// Rz(−θ1) G1⁻¹ T G7⁻¹ Rz(−θ6); its third and fourth columns l, p are free of θ6. These 6
/// equations and the 8 made from them (p·p, p·l, p × l, (p·p) l − 2 (p·l) p) read
/// A(θ3) X45 = B X12 with X45 = (s4 s5, s4 c5, c4 s5, c4 c5, s4, c4, s5, c5, 1), X12 likewise in
/// θ1, θ2 (without the 1), A = A0 + c3 A1 + s3 A2 (14 × 9) and B (14 × 8). The coefficients are
/// fitted exactly from samples of the two sides on a grid of angles (left once per chain, right per
/// pose). The left null space of B removes X12: 6 equations in X45; the half-angle tangents of
/// θ4, θ5 (measured from fixed offsets) and one more set multiplied by x4 give M(θ3) m = 0
/// (12 × 12, m the monomials x4^i x5^j, i ≤ 3, j ≤ 2, M = M0 + cos θ3' M1 + sin θ3' M2).
/// θ3 (Determinant, the default): det M(θ3') is a trigonometric polynomial of degree 8 (the
/// half-angle form's factor (1 + x3²)^4 divided out), interpolated from 17 values computed by an LU
/// that skips M's zero blocks, its real roots isolated on the circle (poly::trig_real_roots); where
/// it cannot resolve a root cluster (|det| within rounding of zero over an interval) or a root's
/// null vector is not a monomial vector, the pose is redone by the eigenvalues (Eigenvalues: the
/// 24 × 24 companion matrix of M(x3) = M0 + x3 M1 + x3² M2, x3 = tan(θ3'/2), or its QZ pencil when
/// M2 is ill-conditioned). Where every solution shares θ3 with another (a symmetry, as on the
/// FANUC CRX, Yaskawa HC10 and ROKAE xMate), det M = ± q² with q of degree 4: q is fitted to the
/// samples and its roots are the double roots. m is the null vector of M(θ3) by inverse
/// iteration (for two solutions sharing θ3: the two-dimensional null space, and the combinations
/// in it that are monomial vectors, from quadratics); θ4, θ5 from ratios of m, θ1, θ2 from
/// B X12 = A X45, θ6 from the remaining rotation; each candidate is Newton-polished on fk and kept
/// when fk matches T to 1e-10 (position relative to the reach, rotation in rad).
/// The equations above are one grouping of the joints (General6RVariant{false, 0}); special axes
/// (intersecting, parallel: a_i = 0, α_i = 0 or π) can make it degenerate (B loses rank, det M
/// vanishes identically), and another grouping then is regular: the loop started at joint 5 or 6,
/// or the reversed loop, so that the special pairs fall where they do no harm. One prismatic joint
/// (e.g. RRPRRR) is allowed as the root of a grouping that makes it θ3: the left side is then
/// quadratic in its displacement d3 (in units of the reach), M(d3) = M0 + d3 M1 + d3² M2, solved by
/// the eigenvalues of d3 = σ + 1/y (M's d3² coefficient is singular); the method is Eigenvalues.
class General6R {
 public:
  /// The 6 groupings tried, in order: each joint eliminated once.
  static constexpr int kVariants = 6;
  /// The i-th grouping (i < kVariants): forward first 0, 4, 5, then reversed first 0, 4, 5.
  static General6RVariant variant_at(int i) noexcept { return {i >= 3, (i % 3 == 0) ? 0 : (i % 3 == 1 ? 4 : 5)}; }

  /// Of the groupings for which the elimination is regular (three fixed probe poses must give back
  /// their angles), the best conditioned: preferably one whose θ3 no two solutions of those poses
  /// share (their determinant's roots would be double), or every solution shares with another (the
  /// determinant is then a square, solved as such), and whose solutions are accurate to 1e-9
  /// before their Newton polish; of those, on a survey of 16 more poses, the one that misses the
  /// fewest, then redoes the fewest by the eigenvalues (the fastest), then the most accurate. Auto
  /// becomes Eigenvalues if the determinant could not resolve three in four of the poses, else
  /// Determinant. Throws std::invalid_argument unless the chain has 6 joints, at most one of them
  /// prismatic (then only the grouping with it as θ3, not with Determinant, and that grouping must
  /// miss at most 2 of its survey's poses), and some grouping passes (e.g. not for coaxial or
  /// degenerate chains).
  explicit General6R(const Chain& chain, General6RMethod method = General6RMethod::Auto);
  /// This grouping only (Auto: Determinant); throws std::invalid_argument if it fails the self-check.
  General6R(const Chain& chain, const General6RVariant& variant,
            General6RMethod method = General6RMethod::Auto);

  /// All real solutions for T (angles in (−π, π], a displacement as is; limits not applied), at most 16, distinct to
  /// 1e-7; writes min(k, capacity) rows of 6 to out and returns k. Never throws: should the eigenvalue
  /// iteration not converge where it alone decides, the pose gets no rows.
  int solve(const Mat4& T, double* out, int capacity) const;

  const Chain& chain() const noexcept { return chain_; }
  /// Determinant or Eigenvalues (Auto is resolved by the constructor).
  General6RMethod method() const noexcept { return method_; }
  const General6RVariant& variant() const noexcept { return variant_; }

 private:
  // how a grouping does on probe poses
  struct Probe {
    bool regular = true;     // the self-check's poses all solved
    bool shared = false;     // two solutions of a pose share θ3
    bool unpaired = false;   // a solution of a pose shares θ3 with no other
    bool square = false;     // solved with det M = ± q(θ3)² (every solution paired: see square_)
    int poses = 0, missed = 0;  // poses solved, and those whose generating angles were not found
    int redone = 0;          // poses the determinant could not resolve (redone by the eigenvalues)
    double raw_error = 0.0;  // the largest error of the solutions before their Newton polish
    bool accurate() const noexcept;
  };
  // fits the grouping's left side; square: see square_
  void fit(const General6RVariant& variant, bool square = false);
  // fit, and the self-check (three fixed poses); a grouping whose solutions all pair up in θ3 is
  // checked again with square_
  Probe setup(const General6RVariant& variant);
  // the self-check's three poses
  Probe self_check();
  // solves fk(q), adds to quality; whether q is among the solutions
  bool probe(const double* q, Probe& quality) const;
  // |a − b| of joint j's values: mod 2π, a prismatic joint's in units of the reach
  double gap(int j, double a, double b) const noexcept;
  // with a prismatic joint: Eigenvalues (Determinant refused)
  void eigenvalues_for_a_prismatic_root();
  int solve_impl(const Mat4& T, double* out, int capacity, Probe* probe) const;

  Chain chain_;
  int prismatic_ = -1;  // the prismatic joint (then the root θ3 is its displacement d3), or −1
  General6RVariant variant_;
  int role_[6];                         // the chain's joint in each role θ1 … θ6
  Mat4 Kinv_[6];                        // inverses of the loop's links (in units of scale_), Kinv_[5] per pose
  Mat4 G0inv_, G6inv_;                  // K6⁻¹ = G1⁻¹ T' G7⁻¹ (T' = T, or T⁻¹ reversed)
  int slot_[3];                         // the links A, B, C of the right side A Rz(−θ2) B Rz(−θ1) C
  double offset_[3];                    // θ3, θ4, θ5 = half-angle variable + offset
  double offset_cos_[3], offset_sin_[3];
  Eigen::Matrix<double, 14, 27> left_;  // (1, c3', s3') ⊗ X45' coefficients of the 14 left quantities
  Eigen::Matrix<double, 14, 27> leftK_;  // the same in the monomials of the half-angle tangents x4, x5
  double scale_;                        // the reach: the length unit inside, and of the tolerance
  // the solutions pair up sharing θ3 (a symmetry of the geometry, as on the FANUC CRX, Yaskawa HC10
  // and ROKAE xMate: pairs share the last two joints), so det M = ± q² with q a trigonometric
  // polynomial of degree 4, fitted to det M's samples: q's roots are det M's, all double
  bool square_ = false;
  General6RMethod method_;
};

}  // namespace screwkit::ik
