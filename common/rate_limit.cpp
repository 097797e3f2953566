#include "rate_limit.h"

namespace fishrl {

bool LogRateLimiter::allow(const std::string& kind, const std::string& peer, uint64_t* suppressed) {
  ++totals_[kind];
  // Bound memory under a flood of distinct peers: forget everything once the table grows large.
  if (buckets_.size() > 10000) buckets_.clear();
  auto& b = buckets_[{kind, peer}];
  auto now = std::chrono::steady_clock::now();
  if (now - b.window_start > std::chrono::minutes(1)) {
    b.window_start = now;
    b.in_window = 0;
  }
  if (b.in_window >= per_minute_) {
    ++b.suppressed;
    return false;
  }
  ++b.in_window;
  if (suppressed) *suppressed = b.suppressed;
  b.suppressed = 0;
  return true;
}

}  // namespace fishrl
