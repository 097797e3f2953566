#include "policy_cache.h"

#include <algorithm>

#include "crc32c.h"

namespace fishrl {

bool PolicyCache::put(const wire::Weights& w, std::string* why) {
  if (w.version() == 0) {
    if (why) *why = "weights version 0 is reserved";
    return false;
  }
  const uint32_t crc = crc32c(w.blob());
  if (crc != w.crc32c()) {
    if (why) *why = "checksum mismatch on weights version " + std::to_string(w.version());
    return false;
  }
  // Evict the least recently stored version, not the lowest: an evaluation may lease an older checkpoint's
  // weights after newer ones arrived, and must find them after fetching them.
  if (cache_.count(w.version())) order_.erase(std::find(order_.begin(), order_.end(), w.version()));
  cache_[w.version()] = w;
  order_.push_back(w.version());
  while (cache_.size() > keep_) {
    cache_.erase(order_.front());
    order_.pop_front();
  }
  return true;
}

const wire::Weights* PolicyCache::get(uint64_t version) const {
  auto it = cache_.find(version);
  return it == cache_.end() ? nullptr : &it->second;
}

}  // namespace fishrl
