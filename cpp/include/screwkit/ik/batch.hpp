// Many poses at once: the inverse kinematics of a pose batch on a pool of threads.
#pragma once

#include <algorithm>
#include <exception>
#include <thread>
#include <type_traits>
#include <vector>

#include "screwkit/ik/closed_form.hpp"

namespace screwkit::ik {

/// The number of threads parallel_ranges uses: num_threads (0: all hardware threads), at most the
/// hardware threads (more would only share the same cores) and at most m.
inline int thread_count(long m, int num_threads) noexcept {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = num_threads > 0 ? std::min(num_threads, hardware) : hardware;
  return static_cast<int>(std::min<long>(threads, std::max<long>(m, 1)));
}

/// Calls fn(lo, hi, t) for the thread_count(m, num_threads) contiguous ranges [lo, hi) splitting
/// [0, m), each on its own thread; t is the range's index, 0 being the calling thread.
/// An exception thrown by fn on any thread is rethrown on the calling thread after all have joined
/// (the first one, by range index). A thread that cannot be started (the system's limit) leaves
/// its range, and those after it, to the calling thread: fewer threads, never an abort.
template <class Fn>
void parallel_ranges(long m, int num_threads, Fn&& fn) {
  const int threads = thread_count(m, num_threads);
  std::vector<std::exception_ptr> errors(threads);
  auto range = [&](int t) {
    try {
      fn(m * t / threads, m * (t + 1) / threads, t);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  int started = 1;
  try {
    pool.reserve(threads);
    for (; started < threads; ++started) pool.emplace_back(range, started);
  } catch (const std::exception&) {  // std::system_error (no thread) or std::bad_alloc
  }
  range(0);
  for (int t = started; t < threads; ++t) range(t);
  for (auto& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

/// Calls fn(i, t) for i in [0, m) split into contiguous ranges over `num_threads` threads
/// (0: all hardware threads); t is the thread's index, 0 being the calling thread.
template <class Fn>
void parallel_for(long m, int num_threads, Fn&& fn) {
  parallel_ranges(m, num_threads, [&](long lo, long hi, int t) {
    for (long i = lo; i < hi; ++i) fn(i, t);
  });
}

/// Solves Ts[0..m) with `solver` on `num_threads` threads (0: all): pose i writes at most
/// `per_pose` rows to out + 6·per_pose·i and its total count to counts[i] (as solve() does).
/// No allocation besides the threads.
inline void solve_batch(const ClosedFormIK& solver, const Mat4* Ts, long m, double* out, int per_pose,
                        int* counts, const SolveOptions& options = {}, int num_threads = 0) {
  parallel_for(m, num_threads, [&](long i, int) {
    counts[i] = solver.solve(Ts[i], out + 6L * per_pose * i, per_pose, options);
  });
}

/// Solves the m poses pose_at(i) (anything returning a Mat4 for i in [0, m)) on `num_threads`
/// threads into rows of `out` packed in pose order, counts[i] rows for pose i; `capacity` rows are
/// shared among the threads in proportion to their poses. Returns the number of rows written, or
/// −(rows needed) when a thread ran out of room (counts are then complete, the rows are not; with
/// one thread and capacity = rows needed it always fits). No allocation besides the threads.
template <class PoseAt, class = std::enable_if_t<std::is_invocable_v<PoseAt&, long>>>
long solve_batch_packed(const ClosedFormIK& solver, PoseAt&& pose_at, long m, double* out, long capacity,
                        int* counts, const SolveOptions& options = {}, int num_threads = 0) {
  if (m <= 0) return 0;
  constexpr int kMaxThreads = 256;
  const int threads = std::min(thread_count(m, num_threads), kMaxThreads);
  long begin[kMaxThreads], used[kMaxThreads];
  bool overflow[kMaxThreads];
  parallel_ranges(m, threads, [&](long lo, long hi, int t) {
    const long end = capacity * hi / m;
    long row = begin[t] = capacity * lo / m;
    overflow[t] = false;
    for (long i = lo; i < hi; ++i) {
      const long room = end - row;
      const int k = solver.solve(pose_at(i), out + 6 * row, static_cast<int>(std::min<long>(room, 1L << 30)), options);
      counts[i] = k;
      overflow[t] |= k > room;
      row += std::min<long>(k, room);
    }
    used[t] = row - begin[t];
  });
  long total = 0;
  for (long i = 0; i < m; ++i) total += counts[i];
  if (std::any_of(overflow, overflow + threads, [](bool o) { return o; })) return -total;
  for (long t = 0, row = 0; t < threads; row += used[t++])  // close the gaps between the threads' parts
    if (begin[t] != row) std::copy(out + 6 * begin[t], out + 6 * (begin[t] + used[t]), out + 6 * row);
  return total;
}

/// solve_batch_packed for the poses Ts[0..m).
inline long solve_batch_packed(const ClosedFormIK& solver, const Mat4* Ts, long m, double* out, long capacity,
                               int* counts, const SolveOptions& options = {}, int num_threads = 0) {
  return solve_batch_packed(solver, [Ts](long i) -> const Mat4& { return Ts[i]; }, m, out, capacity, counts, options,
                            num_threads);
}

}  // namespace screwkit::ik
