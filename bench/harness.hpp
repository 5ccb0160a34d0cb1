// The timing harness shared by the C++ benchmarks (bench_kinematics.cpp, bench_ik.cpp); see
// bench/README.md. No external benchmark library, so that libraries can be interleaved:
//
//  * every operation is a batch of K calls on pre-generated inputs (cycled through a pool of
//    kPool), timed with std::chrono::steady_clock; K is calibrated so that a batch lasts ~target_us;
//  * the rounds are interleaved — in each round every operation runs one batch, in a freshly
//    shuffled order — so slow drifts of the machine hit all operations alike;
//  * results are per-call medians over the rounds, with the 25th/75th percentiles;
//  * each result goes through a DoNotOptimize-style asm sink.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace bench {

// ---- sinks (the Google Benchmark idiom) -------------------------------------------------------
template <class T>
inline __attribute__((always_inline)) void do_not_optimize(T const& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}
template <class T>
inline __attribute__((always_inline)) void do_not_optimize(T& value) {
  asm volatile("" : "+r,m"(value) : : "memory");
}

using Clock = std::chrono::steady_clock;
constexpr std::size_t kPool = 1024;  // inputs cycled through; power of two

struct Stat {
  double median, p25, p75;  // ns per call
};

struct Op {
  std::string group;  // row of the table
  std::string lib;    // column of the table
  std::function<double(long)> batch;  // runs K calls, returns elapsed ns
  long K = 1;
  std::vector<double> per_call;  // ns per call, one per round
};

// Wraps body(i) (i = input index in [0, kPool)) into a timed batch of K calls. The lambda is
// inlined into the loop; std::function is paid once per batch.
template <class Body>
std::function<double(long)> make_batch(Body body) {
  return [body](long K) mutable {
    std::size_t i = 0;
    const auto t0 = Clock::now();
    for (long k = 0; k < K; ++k) {
      body(i);
      i = (i + 1) & (kPool - 1);
    }
    const auto t1 = Clock::now();
    return std::chrono::duration<double, std::nano>(t1 - t0).count();
  };
}

inline double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

inline Stat stat_of(const Op& op) {
  return Stat{quantile(op.per_call, 0.5), quantile(op.per_call, 0.25), quantile(op.per_call, 0.75)};
}

// Calibrates K per op (after a warm-up of 1000 calls), then runs `rounds` interleaved rounds.
inline void run_interleaved(std::vector<Op>& ops, int rounds, double target_us, unsigned seed = 7) {
  for (Op& op : ops) {
    op.batch(1000);  // warm-up
    long K = 16;
    double t = 0;
    while ((t = op.batch(K)) < 0.2 * target_us * 1e3 && K < (1L << 30)) K *= 2;
    op.K = std::max<long>(16, static_cast<long>(K * (target_us * 1e3) / std::max(t, 1.0)));
  }
  std::vector<std::size_t> order(ops.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::mt19937 shuf(seed);
  for (int r = 0; r < rounds; ++r) {
    std::shuffle(order.begin(), order.end(), shuf);
    for (std::size_t k : order) ops[k].per_call.push_back(ops[k].batch(ops[k].K) / ops[k].K);
  }
}

inline const Op* find_op(const std::vector<Op>& ops, const std::string& group, const std::string& lib) {
  for (const Op& op : ops)
    if (op.group == group && op.lib == lib) return &op;
  return nullptr;
}

// SplitMix64 (Steele, Lea & Flood 2014): a tiny generator that bench_ik.py reproduces bit for bit,
// so the C++ and Python IK benchmarks solve exactly the same joint vectors.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() noexcept {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [lo, hi): the top 53 bits as a double in [0, 1).
  double uniform(double lo, double hi) noexcept {
    return lo + (hi - lo) * (static_cast<double>(next() >> 11) * 0x1.0p-53);
  }
};

// Position error (m) and rotation angle (rad) of pose A relative to pose B (the IK benchmarks'
// accuracy columns).
template <class Mat4>
void pose_error(const Mat4& A, const Mat4& B, double* pos, double* rot) {
  *pos = (A.template topRightCorner<3, 1>() - B.template topRightCorner<3, 1>()).norm();
  const auto D = (A.template topLeftCorner<3, 3>().transpose() * B.template topLeftCorner<3, 3>()).eval();
  const double sx = D(2, 1) - D(1, 2), sy = D(0, 2) - D(2, 0), sz = D(1, 0) - D(0, 1);
  *rot = std::atan2(0.5 * std::sqrt(sx * sx + sy * sy + sz * sz), 0.5 * (D.trace() - 1.0));
}

}  // namespace bench
