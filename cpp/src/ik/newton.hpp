// Internal: Newton refinement of an inverse-kinematics candidate on the chain's forward kinematics,
// shared by the closed-form and the general 6R solvers.
#pragma once

#include "screwkit/kinematics/chain.hpp"

namespace screwkit::detail {

/// What a solver already has at its candidate q: cos q_i, sin q_i (all joints revolute), and
/// optionally J_s(q) and fk(q).
struct NewtonStart {
  const double* cos_q;
  const double* sin_q;
  const Jacobian* J = nullptr;
  const Mat4* F = nullptr;
};

/// Newton steps on the space twist error of fk(q) against T, J_s dq = [dw; dp − dw × p] (joint
/// `fixed`, if ≥ 0, held: a free angle), at most `iterations` evaluations of fk, stopping once the
/// error max(|dp| / scale, |dw|) is below 1e-15 or above `give_up`; q is left at the best iterate.
/// True when fk(q) then matches T to 1e-10 (position relative to `scale`, rotation in rad). J_s is
/// evaluated only where a step is taken; with `start`, fk and J_s come from cosines and sines
/// (updated by the steps' small rotations), without trigonometric calls.
bool refine_on_fk(const Chain& chain, const Mat4& T, double* q, int fixed, double scale, int iterations,
                  double give_up, const NewtonStart* start = nullptr);

/// The starts for the two solutions near a fold (J_s(q0) nearly singular, as at a double root of a
/// nearby family's closed form): with J = U S Vᵀ (twist rows and prismatic columns in units of
/// `scale`), q0 moved by the least-squares step in the 5 regular directions to q1, then along the
/// null direction v6 to the real roots t of u6ᵀ e(q1 + t v6) ≈ e1 + g t + ½ κ t² (g, κ by central
/// differences; no real root: the vertex). Writes 1 or 2 starts (6 each) and returns how many.
int fold_starts(const Chain& chain, const Mat4& T, const double* q0, double scale, double* starts);

}  // namespace screwkit::detail
