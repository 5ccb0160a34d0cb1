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

}  // namespace screwkit::detail
