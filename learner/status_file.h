// RUN/status.json: the run's state for a person watching a cluster, rewritten atomically every few seconds
// (written to status.json.tmp, then renamed over status.json, so a reader never sees half a file).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace fishrl {

struct WorkerStatus {
  std::string id, host;
  uint32_t pid = 0;
  bool connected = true;  // false: purged (silent too long) and not back
  bool busy = false;      // holds a lease
  uint64_t episodes = 0;  // accepted from it
  double last_seen_s_ago = 0;
  uint64_t lost = 0;      // times purged
  uint64_t reissued = 0;  // leases taken from it and reissued
};

struct RunStatus {
  std::string run, job, stage;  // stage: the pipeline's current stage, else the job's name
  std::string line;             // the status line the log prints
  double progress = 0;          // 0..1 of the current job (or pipeline stage), -1 unknown
  double eta_s = -1;            // -1 unknown
  double frames_per_s = 0;
  double uptime_s = 0;
  uint64_t episodes_accepted = 0, frames_accepted = 0, episodes_abandoned = 0;
  uint64_t leases_in_flight = 0, leases_queued = 0, reissued = 0, workers_lost = 0;
  uint64_t bad_messages = 0, chunks_dropped = 0, send_failures = 0;
  double longest_loop_gap_s = 0;  // the event loop's longest turn since the start
  std::vector<WorkerStatus> workers;
};

std::string status_json(const RunStatus& s);
// Atomically replaces PATH (via PATH.tmp); false (and the old file kept) if it cannot be written.
bool write_status_file(const std::string& path, const RunStatus& s);

}  // namespace fishrl
