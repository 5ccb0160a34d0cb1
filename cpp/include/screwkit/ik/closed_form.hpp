// Closed-form inverse kinematics of 6-joint chains (Aydın & Kucuk; Pieper; Paden–Kahan):
//  * spherical wrist (axes 4, 5, 6 meet in a point) with any R/P positioning joints 1–3 of any
//    geometry: the wrist centre is decoupled, the positioning joints come from two invariants of
//    joint 2 (closed form when axes are parallel/intersecting, else Pieper's quartic), the wrist
//    angles from the quaternion of the remaining rotation (Aydın–Kucuk eqs. 42–44), or for an
//    oblique wrist (axis 5 not perpendicular to 4 and 6) from subproblems 2 and 1;
//  * three parallel axes (2, 3, 4) with axes 5 and 6 intersecting (UR-type arms), by subproblems.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "screwkit/ik/general_6r.hpp"
#include "screwkit/kinematics/chain.hpp"

namespace screwkit::ik {

/// Closed-form families: axes 4, 5, 6 meeting (Aydın–Kucuk, Pieper); axes 2, 3, 4 parallel (UR type, or
/// axes 5, 6 skew: a quartic in q1 or q5); none.
enum class Family : std::uint8_t { SphericalWrist, ThreeParallel, None };

struct Classification {
  Family family = Family::None;
  std::string name;    ///< e.g. "spherical wrist, RRR positioning"
  std::string detail;  ///< the geometry found (parallel / intersecting axes), or why none applies
  bool reversed = false;  ///< found on the reversed chain (tool to base): T⁻¹ is solved
};

/// The chain from the tool to the base: joints 6 … 1, screws −Ad(M⁻¹) S_i, home M⁻¹, so that
/// fk_reversed(q6, …, q1) = fk(q)⁻¹ (limits reversed along).
Chain reversed_chain(const Chain& chain);

/// Names the closed-form family of a chain — or of its reversed chain (e.g. a wrist at the base);
/// axes count as parallel / intersecting / orthogonal when they are so to `tol` (relative to the
/// arm's size for distances).
Classification classify(const Chain& chain, double tol = 1e-9);

/// Per-solution flags (for a reversed-chain family they name the reversed chain's joints: there
/// "θ4" is joint 3, "θ5" joint 2 and "q1" joint 6 of the chain).
enum SolutionFlag : std::uint8_t {
  kWristSingular = 1,     ///< θ5 at 0 or π: only θ4 ± θ6 is determined (θ4 from q_ref, else 0, moved into the limits)
  kPositionSingular = 2,  ///< the wrist centre on joint 1's axis: q1 from q_ref (else 0), with limits moved to the feasible q1 nearest it (without q_ref and joint 1 limited: the middle of the widest feasible arc)
};

struct SolveOptions {
  bool limits = true;             ///< wrap into joint limits (rows outside them dropped)
  const double* q_ref = nullptr;  ///< n values: sort by distance to it, pick free angles and copies near it
  /// With limits: every 2π copy of each joint inside them (false: each branch once, each joint in
  /// the copy nearest q_ref, else nearest the middle of its limits).
  bool all_copies = false;
  /// > 0: at most this many rows: without q_ref the first found; with q_ref the nearest, once all
  /// the rows fit in the capacity (when they do not, the total is returned as without the cap, to
  /// size the buffer: a batch with q_ref and a cap needs room for every row of a pose)
  int max_solutions = 0;
};

/// An immutable closed-form solver for one chain; solve() is thread-safe and allocation-free.
class ClosedFormIK {
 public:
  /// Most solutions before joint-limit copies: 8 for the closed-form families, 16 for a general 6R.
  static constexpr int kMaxBranches = 16;
  /// Most 2π copies of one joint: a revolute range of this many turns or more (or a half-infinite
  /// one) gives one copy, in the turn next to a finite bound (none: the angle in (−π, π]).
  static constexpr int kMaxCopies = 16;
  /// A 6R chain without a family to `tol` but with one to this tolerance (e.g. a calibrated arm,
  /// wrist axes missing each other by 1e-4 of the reach), should General6R refuse it, is solved by
  /// that family's closed form on the chain itself, every branch Newton-polished on fk (20 steps);
  /// should its General6R need the eigenvalue method and the family be a spherical wrist, by that
  /// closed form first and General6R for the poses where it is in doubt.
  static constexpr double kNearFamilyTol = 1e-2;
  /// A chain with a prismatic joint and no family within 1e-9 but one within this: that family's
  /// closed form on the chain (Newton-polished) rather than the elimination (nearly degenerate
  /// there: its only grouping has the prismatic joint as the root).
  static constexpr double kNearSlideTol = 5e-4;
  /// A chain with a prismatic joint and a family within this (not kNearSlideTol): that family's
  /// closed form on the chain, and the elimination where that is in doubt (near the family's
  /// singularities); each alone loses a few poses (the elimination where roots cluster at a fold,
  /// the closed form where the chain's solutions move far from the family's).
  static constexpr double kNearSlideBand = 5e-2;

  /// A 6R chain with no closed-form family (special axes, a calibrated arm near a family, or a
  /// general geometry) is solved by the general 6R elimination (General6R, with the best
  /// conditioned grouping of the joints); throws std::invalid_argument naming the cause for a chain
  /// that cannot be solved (fewer than 6 independent motions, not 6 joints, prismatic joints
  /// without a family).
  explicit ClosedFormIK(const Chain& chain, double tol = 1e-9);

  const Chain& chain() const noexcept { return chain_; }
  const Classification& classification() const noexcept { return class_; }

  /// All distinct solutions q (row-major, n per row) with fk(q) = T (T rigid). Each is verified: a
  /// branch whose equations (wrist-centre position, subproblem matches) hold to 1e-13 and that used
  /// no double root reproduces T up to rounding, as fk(q) = T follows from them exactly; any other
  /// is Newton-refined on fk and kept only if fk(q) matches T to 1e-10 (position relative to the
  /// arm's reach, rotation in rad). With q_ref, the rows written are sorted by distance to it (when
  /// the count exceeds `capacity`, the first `capacity` found are the ones written and sorted). Writes at most `capacity` rows to
  /// `out` (and flags, if given) and returns the total number found (0: unreachable).
  /// `free_interval` (kFreePerRow = 4 per row, if given): first, for a wrist-singular row, the range
  /// of θ4 (the free angle) over which the row as written, moved along its self-motion (θ4 + δ,
  /// θ6 ∓ δ), keeps joints 4 and 6 inside their limits (±∞ without limits; [θ4, θ4] when the wrist
  /// is only nearly singular); then, for a position-singular row (the wrist centre on axis 1), the
  /// range of q1 (the free angle) over which the branch re-solved at that q1 keeps every joint
  /// inside the limits (found on a 5° grid, its ends bisected to ~1e-5 rad; ±∞ without limits and
  /// where every q1 is feasible, within joint 1's limits); NaN where a row is not so singular. At a
  /// singular wrist with limits, the row is the representative inside the limits nearest q_ref's
  /// θ4, else the middle of that range, and a branch with none inside them is dropped. A
  /// non-finite T gives 0 rows.
  int solve(const Mat4& T, double* out, int capacity, const SolveOptions& options = {},
            std::uint8_t* flags = nullptr, double* free_interval = nullptr) const;
  static constexpr int kFreePerRow = 4;  ///< free_interval's entries per row: θ4's range, then q1's

  /// Upper bound of solve()'s count for any pose (limits and all_copies: joint-limit copies included).
  int max_solutions(bool limits = true, bool all_copies = true) const noexcept;
  /// Number of 2π copies of joint j's angle that its limits hold at most (1 for prismatic joints).
  int copies(int j) const noexcept;
  /// What solves this chain: "closed form" (its family's), "elimination" (General6R), "near
  /// family" (the closed form of a family the chain is within kNearFamilyTol of, Newton-polished)
  /// or "elimination and near family" (the near family's closed form, and the elimination for the
  /// poses where that is in doubt, their rows merged: a prismatic chain within kNearSlideBand of a
  /// family, a 6R near a spherical-wrist family whose elimination needs its eigenvalue method).
  const char* route() const noexcept {
    return general_ ? (near_ ? "elimination and near family" : "elimination") : near_ ? "near family" : "closed form";
  }
  /// Whether joint j's value q is inside its limits: some 2π copy of a revolute angle, a prismatic
  /// displacement itself (both to 1e-12, relative to the arm's size for a displacement).
  bool joint_inside(int j, double q) const noexcept;

  struct Axis {
    JointType type;
    Vec3 a;  ///< unit direction
    Vec3 r;  ///< a point of the axis (normalized coordinates)
  };

 private:
  struct Raw {
    double q[6];
    std::uint8_t flags;
    double residual;  // largest residual of the equations the branch solved (normalized units)
    double free1[2] = {NAN, NAN};  // position-singular with limits: the feasible range of q1 around q[0]
  };
  int solve_spherical(const Mat4& T, const double* q_ref, Raw* raw) const;
  // a family that holds only nearly (defect_ > 0): more starts for Newton on the chain where the
  // family's closed form is a poor one (at folds; with singular_starts, at a nearly singular wrist
  // or wrist centre), appended to raw (nraw grows, at most to capacity); returns whether the
  // closed form is in doubt (a fold, or a candidate near the family's singular sets)
  bool near_family_starts(const Mat4& T, Raw* raw, int& nraw, int capacity, bool singular_starts) const;
  // the wrist centre for the pose T (spherical wrist; normalized units)
  Vec3 wrist_centre_of(const Mat4& T) const;
  // solve; with `doubt` (the elimination then solves the poses in doubt), sets it where a near
  // family's closed form is in doubt (a fold, a candidate near the family's singular sets, or a
  // branch lost or two branches on one solution); without (or with a prismatic joint), more starts
  // there instead
  int solve_impl(const Mat4& T, double* out, int capacity, const SolveOptions& opt, std::uint8_t* flags,
                 double* free_interval, bool* doubt) const;
  int solve_parallel(const Mat4& T, const double* q_ref, Raw* raw) const;
  // orthogonal (Euler) wrist from the quaternions of Wᵀ R456 W Ry(β) of m ≤ 2 positioning branches
  // pos[0..m); oblique wrist by subproblems
  int wrist(const Vec4* q, const Raw* pos, int m, const double* q_ref, Raw* raw) const;
  int wrist_oblique(const Mat3& R456, const double* q_ref, const Raw& pos, Raw* raw) const;
  // Newton refinement on the full forward kinematics (joint `fixed`, if ≥ 0, held: a free angle);
  // true when fk(q) then matches T to 1e-10.
  bool verify_and_refine(const Mat4& T, double* q, int fixed) const;
  // a wrist-singular row moved along its self-motion into the limits (false: impossible)
  bool wrist_within_limits(const Mat4& T, double* q, bool keep, double* sigma_out) const;
  // some 2π copy of every joint inside the limits (θ4, θ6 of a singular wrist: along their self-motion)
  bool inside_limits(const double* q, std::uint8_t flags) const;
  // a position-singular raw row i (q1 free) re-solved with q1 moved to put every joint inside the
  // limits (nearest q_ref's, else the middle of the widest feasible arc); its arc in free1
  void position_within_limits(const Mat4& T, int i, const double* q_free, Raw* raw) const;

  Chain chain_;
  Classification class_;
  std::shared_ptr<const ClosedFormIK> reversed_;  // set when the family is the reversed chain's
  std::shared_ptr<const General6R> general_;      // set when there is no family (a general 6R)
  std::shared_ptr<const ClosedFormIK> near_;       // no family to tol, one within kNearSlideTol, kNearFamilyTol or (beside General6R, prismatic) kNearSlideBand
  int max_branches_ = 8;
  double scale_ = 1.0;  // lengths are divided by it internally
  double defect_ = 0.0;  // how far the geometry is from the family's (within the tolerance): then every branch is refined
  double reach_tol_ = 1e-9;  // a subproblem's |c| beyond its reach by this (relative) is its double root: 10 (spherical wrist: 100) × defect_
  Axis ax_[6];
  Mat4 home_inv_;
  // spherical wrist
  Vec3 wrist_centre_;      // home, normalized
  struct {
    JointType type;
    Vec3 o0, o1, o2;
  } centre_orbit_;         // joint 3's orbit of the wrist centre (see Orbit in the .cpp)
  Vec3 e_dir_[2];          // spherical P2: the projections b1, b2 ⊥ a2; three-parallel: e_dir_[0] ⊥ n
  Vec3 r2_;                // R2 invariant centre
  double f_[2][3];         // invariants on joint 3's orbit of the wrist centre
  bool u_free_ = false;    // a combination mu of the invariants does not depend on joint 3
  double mu_[2] = {0, 0};
  int u_row_ = 0;          // the invariant that depends most on joint 3
  Vec4 wrist_conj_;        // conj(quaternion of the wrist frame W: x, y = a5, z = a4)
  Vec4 wrist_beta_;        // quaternion of W Ry(β), a6 = Ry(β) z in W
  Vec4 home_conj_;         // conj(quaternion of M's rotation)
  double beta_ = 0.0;
  bool oblique_wrist_ = false;  // axis 5 not perpendicular to axes 4 and 6
  // three parallel axes
  Vec3 p6_;                // the point of axis 6 nearest to axis 5 (normalized)
  bool intersect56_ = false;  // axes 5 and 6 meet (UR type)
  double eq5_[2][3] = {};     // n·exp(q5 S5) p6 and n·R5 a6 in (1, cos q5, sin q5)
  double align_q5_[2] = {}, align_sign_[2] = {};  // the q5 with R5 a6 = ±n (axes 4, 6 aligned), where one exists
  int nalign_ = 0;
  double hav_offset_ = 0.0, hav_scale_ = 1.0;  // q5 by haversines: hav(α5n − α56), sin α5n sin α56
  struct {
    double q, c, s;
  } q50_{0.0, 1.0, 0.0};                    // the q5 bringing a6 nearest to n
};

}  // namespace screwkit::ik
