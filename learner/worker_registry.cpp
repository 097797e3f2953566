#include "worker_registry.h"

namespace fishrl {

bool WorkerRegistry::hello(const std::string& id, double now_s) {
  auto it = workers_.find(id);
  if (it == workers_.end()) {
    if (workers_.size() >= max_workers_) return false;
    it = workers_.emplace(id, WorkerEntry{}).first;
  }
  auto& w = it->second;
  w = WorkerEntry{};
  w.id = id;
  w.last_seen_s = now_s;
  return true;
}

WorkerEntry* WorkerRegistry::find(const std::string& id) {
  auto it = workers_.find(id);
  return it == workers_.end() ? nullptr : &it->second;
}

std::vector<std::string> WorkerRegistry::purge(double now_s, double timeout_s) {
  std::vector<std::string> dead;
  for (auto& [id, w] : workers_)
    if (now_s - w.last_seen_s > timeout_s) dead.push_back(id);
  for (auto& id : dead) workers_.erase(id);
  return dead;
}

std::vector<std::string> WorkerRegistry::ready_workers() const {
  std::vector<std::string> out;
  for (auto& [id, w] : workers_)
    if (w.ready) out.push_back(id);
  return out;
}

}  // namespace fishrl
