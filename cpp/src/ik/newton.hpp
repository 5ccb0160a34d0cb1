// Internal: Newton refinement of an inverse-kinematics candidate on the chain's forward kinematics,
// shared by the closed-form and the general 6R solvers.
#pragma once

#include "screwkit/kinematics/chain.hpp"

namespace screwkit::detail {

/// Newton steps on the space twist error of fk(q) against T, J_s dq = [dw; dp − dw × p] (joint
/// `fixed`, if ≥ 0, held: a free angle), at most `iterations`, stopping once the error
/// max(|dp| / scale, |dw|) is below 1e-15 or above `give_up`; q is left at the best iterate.
/// True when fk(q) then matches T to 1e-10 (position relative to `scale`, rotation in rad). J0 and
/// F0, when given, are J_s(q) and fk(q) at the start (the caller had them).
bool refine_on_fk(const Chain& chain, const Mat4& T, double* q, int fixed, double scale, int iterations,
                  double give_up, const Jacobian* J0 = nullptr, const Mat4* F0 = nullptr);

}  // namespace screwkit::detail
