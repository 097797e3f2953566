// Row-parallel loops of the solver (OpenMP), internal to fishrl_cfd: only its .cpp files include this.
//
// A loop body owns the rows it is given: it writes only those rows and reads nothing another row's body
// writes. Then a row's values are computed by the same arithmetic from the same inputs whichever thread
// runs it and however the rows are split, so fields are bit-identical for every thread count. Sums across
// rows are never accumulated per thread: each row (a fixed block, whatever the thread count) keeps its
// own partial sum, and the caller adds the rows in row order (row_sum). Max and min reductions are
// order-independent and may be combined per thread.
//
// With one thread, or a loop smaller than ThreadPolicy::min_cells, the body runs on the calling thread
// without entering OpenMP (an `if(false)` region still builds and frees a team in libgomp on every call).
// Both paths call the same compiled body (run_body is never inlined or cloned), so the serial and the
// parallel path cannot be vectorised or FMA-contracted differently.
#pragma once
#include <omp.h>

#include <algorithm>
#include <atomic>

#include "cfd/grid.h"

namespace fishrl::cfd {

/// The process's counts behind parallel_counts() (parallel.cpp). Relaxed increments: a region costs µs,
/// an uncontended increment ns.
extern std::atomic<long> g_parallel_regions, g_parallel_barriers;
inline void count_region() { g_parallel_regions.fetch_add(1, std::memory_order_relaxed); }
inline void count_barriers(long n) { g_parallel_barriers.fetch_add(n, std::memory_order_relaxed); }

/// A body sample (signed distance to a NACA section, its normal) costs about as much as this many cells of
/// a stencil loop: body loops pass rows x columns x kSampleWork as their work.
inline constexpr long kSampleWork = 32;

/// team_size(policy, units, work, min_units) = threads for a loop of `work` cell updates over `units`
/// independent units (rows): 1 below policy.min_cells or with one thread, else at most policy.count and
/// at least min_units units per thread.
inline int team_size(const ThreadPolicy& policy, int units, long work, int min_units = 1) {
  if (policy.count <= 1 || work < policy.min_cells) return 1;
  return std::max(1, std::min(policy.count, units / std::max(1, min_units)));
}

/// run_body(fn, args...) = fn(args...), never inlined or cloned: a loop body called through it is one piece
/// of machine code for the serial and the parallel path alike.
template <class F, class... A>
[[gnu::noinline, gnu::noclone]] void run_body(F& fn, A... args) {
  fn(args...);
}

/// for_rows(policy, j0, j1, work, fn): fn(ja, jb, t) on consecutive row ranges covering [j0, j1), one per
/// thread of the team (t = its index, for per-thread scratch); with a team of one, fn(j0, j1, 0) on the
/// calling thread. For stencil loops (every row costs the same).
template <class F>
void for_rows(const ThreadPolicy& policy, int j0, int j1, long work, F&& fn) {
  const int n = j1 - j0;
  const int team = team_size(policy, n, work);
  if (team <= 1) {
    run_body(fn, j0, j1, 0);
    return;
  }
  count_region();
#pragma omp parallel num_threads(team)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    run_body(fn, j0 + int(long(n) * t / nt), j0 + int(long(n) * (t + 1) / nt), t);
  }
}

/// for_each_row(policy, j0, j1, work, fn): fn(j, t) for every row of [j0, j1), rows handed out one at a
/// time to the team's threads (body loops, whose rows cost very different amounts); in order on the
/// calling thread with a team of one.
template <class F>
void for_each_row(const ThreadPolicy& policy, int j0, int j1, long work, F&& fn) {
  const int team = team_size(policy, j1 - j0, work);
  if (team <= 1) {
    for (int j = j0; j < j1; ++j) run_body(fn, j, 0);
    return;
  }
  count_region();
  count_barriers(1);  // the loop's own, before the join
#pragma omp parallel num_threads(team)
  {
    const int t = omp_get_thread_num();
#pragma omp for schedule(dynamic, 1)
    for (int j = j0; j < j1; ++j) run_body(fn, j, t);
  }
}

/// row_sum(partial, n) = partial[0] + partial[1] + ... + partial[n − 1], left to right: the fixed order in
/// which per-row partial sums are combined.
inline double row_sum(const double* partial, int n) {
  double s = 0;
  for (int j = 0; j < n; ++j) s += partial[j];
  return s;
}

}  // namespace fishrl::cfd
