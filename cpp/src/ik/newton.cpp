#include "newton.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>

#include "screwkit/lie/so3.hpp"

namespace screwkit::detail {

bool refine_on_fk(const Chain& chain, const Mat4& T, double* q, int fixed, double scale, int iterations,
                  double give_up, const Jacobian* J0, const Mat4* F0) {
  Eigen::Map<Eigen::Matrix<double, 6, 1>> qv(q);
  const Mat3 RT = T.topLeftCorner<3, 3>();
  const Vec3 pT = T.topRightCorner<3, 1>();
  Eigen::Matrix<double, 6, 1> best = qv;
  double best_err = 1e300;
  for (int it = 0; it < iterations; ++it) {
    Mat4 F;
    const Jacobian J = (it == 0 && J0 && F0) ? (F = *F0, *J0) : chain.jacobian_space(qv, F);
    const Vec3 dp = pT - F.topRightCorner<3, 1>();
    const Vec3 dw = lie::vee3(RT * F.topLeftCorner<3, 3>().transpose());  // ≈ rotation error (small)
    const double err = std::max(dp.norm() / scale, dw.norm());
    if (err < best_err) best_err = err, best = qv;
    if (err <= 1e-15 || err > give_up) break;
    Twist V;
    V << dw, dp - dw.cross(Vec3(F.topRightCorner<3, 1>()));
    if (fixed < 0) {
      const Eigen::Matrix<double, 6, 6> Js = J;
      qv += Js.partialPivLu().solve(V);
    } else {
      Eigen::Matrix<double, 6, 5> Jr;
      for (int j = 0, k = 0; j < 6; ++j)
        if (j != fixed) Jr.col(k++) = J.col(j);
      const Eigen::Matrix<double, 5, 1> d = Jr.colPivHouseholderQr().solve(V);
      for (int j = 0, k = 0; j < 6; ++j)
        if (j != fixed) qv[j] += d[k++];
    }
  }
  qv = best;
  return best_err <= 1e-10;
}

}  // namespace screwkit::detail
