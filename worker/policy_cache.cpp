#include "policy_cache.h"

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
  cache_[w.version()] = w;
  while (cache_.size() > keep_) cache_.erase(cache_.begin());
  return true;
}

const wire::Weights* PolicyCache::get(uint64_t version) const {
  auto it = cache_.find(version);
  return it == cache_.end() ? nullptr : &it->second;
}

}  // namespace fishrl
