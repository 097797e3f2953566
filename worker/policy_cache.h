// The worker's only state across episodes: policy weights by version, each verified by its checksum.
#pragma once
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>

#include "wire.pb.h"

namespace fishrl {

class PolicyCache {
 public:
  explicit PolicyCache(size_t keep = 4) : keep_(keep) {}
  // Stores the weights if their CRC matches; returns false (and keeps nothing) otherwise.
  bool put(const wire::Weights& w, std::string* why);
  const wire::Weights* get(uint64_t version) const;
  uint64_t newest() const { return cache_.empty() ? 0 : cache_.rbegin()->first; }

 private:
  size_t keep_;
  std::map<uint64_t, wire::Weights> cache_;
  std::deque<uint64_t> order_;  // versions by the time they were stored, oldest first
};

}  // namespace fishrl
