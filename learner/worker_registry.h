// The worker registry: who is connected, when we last heard from them, whether they wait for work.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fishrl {

struct WorkerEntry {
  std::string id;          // = the ZeroMQ routing id the worker chose
  double last_seen_s = 0;  // any message counts as a heartbeat
  double last_sent_s = 0;  // when the learner last sent to it (heartbeats fill silence)
  bool ready = false;      // asked for a lease and has none
  uint64_t weights_version = 0;
};

class WorkerRegistry {
 public:
  explicit WorkerRegistry(size_t max_workers) : max_workers_(max_workers) {}
  // Registers (or re-registers, as new) a worker. False if the registry is full.
  bool hello(const std::string& id, double now_s);
  WorkerEntry* find(const std::string& id);
  // Workers silent for longer than timeout_s; they are removed from the registry.
  std::vector<std::string> purge(double now_s, double timeout_s);
  std::vector<std::string> ready_workers() const;
  std::map<std::string, WorkerEntry>& all() { return workers_; }
  size_t size() const { return workers_.size(); }

 private:
  size_t max_workers_;
  std::map<std::string, WorkerEntry> workers_;
};

}  // namespace fishrl
