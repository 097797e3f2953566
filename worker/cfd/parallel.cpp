#include "cfd/parallel.h"

namespace fishrl::cfd {

std::atomic<long> g_parallel_regions{0}, g_parallel_barriers{0};

ParallelCounts parallel_counts() {
  return {g_parallel_regions.load(std::memory_order_relaxed),
          g_parallel_barriers.load(std::memory_order_relaxed)};
}

}  // namespace fishrl::cfd
