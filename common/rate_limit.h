// Log rate limiting: at most N lines per minute per (fault kind, peer), with a count of what was suppressed.
#pragma once
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

namespace fishrl {

class LogRateLimiter {
 public:
  explicit LogRateLimiter(uint32_t per_minute) : per_minute_(per_minute) {}
  // True if this event may be logged now; `suppressed` receives how many were swallowed since the last one.
  bool allow(const std::string& kind, const std::string& peer, uint64_t* suppressed);
  // Total events seen per kind, logged or not.
  const std::map<std::string, uint64_t>& totals() const { return totals_; }

 private:
  struct Bucket {
    std::chrono::steady_clock::time_point window_start{};
    uint32_t in_window = 0;
    uint64_t suppressed = 0;
  };
  uint32_t per_minute_;
  std::map<std::pair<std::string, std::string>, Bucket> buckets_;
  std::map<std::string, uint64_t> totals_;
};

}  // namespace fishrl
