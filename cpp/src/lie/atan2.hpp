// Internal: a branch-free atan2 within 2 ulp of libm's (tests/cpp/test_atan2.cpp), with no
// quadrant branches to mispredict: ~9 vs ~21 ns per call in throughput, ~28 vs ~32 ns latency on
// the development machine. The closed-form IK makes ~22 atan2 calls per pose. Not public API.
#pragma once

#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace screwkit::detail {

// kAtanHi[9 q + k] + kAtanLo[9 q + k] = K π/4 + σ atan(k/8) for quadrant q: (K, σ) = (0, +), (2, −) if
// |y| > |x|, (4, −) if x < 0, (2, +) if both
inline constexpr double kAtanHi[36] = {
    0.0, 0.12435499454676144, 0.24497866312686414, 0.35877067027057225, 0.4636476090008061,
    0.5585993153435624, 0.6435011087932844, 0.7188299996216245, 0.7853981633974483,
    1.5707963267948966, 1.446441332248135, 1.3258176636680326, 1.2120256565243244, 1.1071487177940904,
    1.0121970114513341, 0.9272952180016122, 0.8519663271732721, 0.7853981633974483,
    3.141592653589793, 3.017237659043032, 2.896613990462929, 2.782821983319221, 2.677945044588987,
    2.5829933382462307, 2.498091544796509, 2.4227626539681686, 2.356194490192345,
    1.5707963267948966, 1.695151321341658, 1.8157749899217608, 1.9295669970654687, 2.0344439357957027,
    2.129395642138459, 2.214297435588181, 2.289626326416521, 2.356194490192345};
inline constexpr double kAtanLo[36] = {
    0.0, -3.1253241424539383e-18, 1.0698755618734451e-17, -2.4623815582638635e-17, 2.2698777452961687e-17,
    -5.4556305485916264e-18, 1.5834785051444286e-17, -2.1478388444456983e-17, 3.061616997868383e-17,
    6.123233995736766e-17, 9.211323971545052e-17, -8.824429373951136e-17, 3.034500430874847e-17, 9.40447137356638e-17,
    6.668797050595929e-17, 4.5397554905923374e-17, -2.831157406069101e-17, 3.061616997868383e-17,
    1.2246467991473532e-16, -6.869902525221314e-17, 1.950326511428876e-16, 9.157734426611613e-17, 1.5527705369303147e-16,
    1.2792031046332694e-16, -4.392407599224622e-18, 1.439430683591923e-16, 9.184850993605148e-17,
    6.123233995736766e-17, 3.0351440199284805e-17, -1.133563127078463e-17, 9.211967560598685e-17, 2.841996617907152e-17,
    5.577670940877603e-17, 1.880894274713276e-16, 3.975395151291068e-17, 9.184850993605148e-17};
inline constexpr double kAtanSigma[4] = {1.0, -1.0, -1.0, 1.0};

/// atan u for |u| ≤ 0.0656 as u (1 + s P(s)), s = u², P of degree 4 by Estrin's scheme (least-squares
/// fit, error 3e-19); V is double or a GCC/Clang vector of doubles.
template <class V>
inline V atan_small(V u) noexcept {
  const V s = u * u, s2 = s * s;
  return u + u * s *
                 ((-0.3333333333333305 + s * 0.19999999999078225) +
                  s2 * ((-0.14285713304356742 + s * 0.1111065380217993) - s2 * 0.0899393079437302));
}

/// K π/4 + σ (atan(k/8) + p) with the sign of y, for quadrant q (see kAtanHi) and p = atan u.
inline double atan2_combine(double y, int q, int k, double p) noexcept {
  return std::copysign(kAtanHi[9 * q + k] + (kAtanLo[9 * q + k] + kAtanSigma[q] * p), y);
}

/// atan2(y, x) by octant reduction to t = min/max ∈ [0, 1], t = c + δ with c = k/8 (k from a
/// single-precision t: the intervals |u| ≤ 0.0656 overlap by more than its error), atan t = atan c +
/// atan u, u = (t − c)/(1 + c t), and a degree-11 odd polynomial (least-squares fit on |u| ≤ 0.0656,
/// error 3e-19); the quadrant and atan c come from one table, K π/4 ± atan c as hi + lo. Zeros,
/// infinities, NaN and |x|, |y| outside (1e-30, 1e30) go to std::atan2 (IEEE special cases
/// unchanged). Errors come from rounding c·max and the divisions (no FMA in a generic x86-64 build).
inline double atan2(double y, double x) noexcept {
  const double ax = std::abs(x), ay = std::abs(y);
  const double num = std::min(ax, ay), den = std::max(ax, ay);
  if (!(den > 1e-30 && den < 1e30 && x == x && y == y)) return std::atan2(y, x);
  const int k = static_cast<int>(static_cast<float>(num) / static_cast<float>(den) * 8.0f + 0.5f);
  const double c = 0.125 * k;
  const double p = atan_small((num - c * den) / (den + c * num));
  return atan2_combine(y, static_cast<int>(ay > ax) + 2 * static_cast<int>(x < 0.0), k, p);
}

/// out[l] = atan2(y[l], x[l]) for l = 0, 1, the same operations as atan2 in the two lanes of an SSE2
/// register where available (two independent atan2 calls cost about 1.2 of one).
inline void atan2_pair(const double* y, const double* x, double* out) noexcept {
#if defined(__SSE2__)
  const __m128d vy = _mm_loadu_pd(y), vx = _mm_loadu_pd(x);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  const __m128d ax = _mm_and_pd(vx, abs_mask), ay = _mm_and_pd(vy, abs_mask);
  const __m128d num = _mm_min_pd(ax, ay), den = _mm_max_pd(ax, ay);
  const __m128d fast = _mm_and_pd(_mm_and_pd(_mm_cmpgt_pd(den, _mm_set1_pd(1e-30)), _mm_cmplt_pd(den, _mm_set1_pd(1e30))),
                                  _mm_cmpord_pd(vx, vy));  // neither is NaN
  if (_mm_movemask_pd(fast) != 3) {
    out[0] = atan2(y[0], x[0]), out[1] = atan2(y[1], x[1]);
    return;
  }
  const __m128 nf = _mm_cvtpd_ps(num), df = _mm_cvtpd_ps(den);  // upper lanes 0: duplicate the lower
  const __m128 t = _mm_div_ps(_mm_movelh_ps(nf, nf), _mm_movelh_ps(df, df));
  const __m128i k = _mm_cvttps_epi32(_mm_add_ps(_mm_mul_ps(t, _mm_set1_ps(8.0f)), _mm_set1_ps(0.5f)));
  const __m128d c = _mm_cvtepi32_pd(k) * 0.125;
  const __m128d p = atan_small((num - c * den) / (den + c * num));
  const int swapped = _mm_movemask_pd(_mm_cmpgt_pd(ay, ax)), negative = _mm_movemask_pd(_mm_cmplt_pd(vx, _mm_setzero_pd()));
  const int k0 = _mm_cvtsi128_si32(k), k1 = _mm_cvtsi128_si32(_mm_srli_si128(k, 4));
  const int q0 = (swapped & 1) + 2 * (negative & 1), q1 = (swapped >> 1) + (negative & 2);
  out[0] = atan2_combine(y[0], q0, k0, _mm_cvtsd_f64(p));
  out[1] = atan2_combine(y[1], q1, k1, _mm_cvtsd_f64(_mm_unpackhi_pd(p, p)));
#else
  out[0] = atan2(y[0], x[0]), out[1] = atan2(y[1], x[1]);
#endif
}

}  // namespace screwkit::detail
