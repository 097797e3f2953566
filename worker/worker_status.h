// What a worker counts about its own link to the learner, and the status line it logs: faults that are
// counted but not logged one by one (send drops) must still reach the person reading the worker's log.
#pragma once
#include <cstdint>
#include <string>

namespace fishrl {

struct WorkerCounters {
  uint64_t episodes = 0;           // leases run to the end (or cancelled), whatever their outcome
  uint64_t send_drops = 0;         // sends the socket refused (its queue to the learner full or gone)
  uint64_t too_large = 0;          // messages not sent: beyond the learner's network.max_message_bytes
  uint64_t reconnects = 0;         // new sockets after the learner went silent or forgot us
  uint64_t bad_messages = 0;       // messages from the learner that did not decode
  uint64_t weights_rejected = 0;   // weights that failed their CRC or did not load
  uint64_t leases_refused = 0;     // leases answered with an Error (busy, garbage)
  uint64_t settings_rejected = 0;  // learner heartbeats whose network settings break config.proto's rules

  bool operator==(const WorkerCounters&) const = default;
};

// "worker ID | episodes 3 | lease 17 step 40 | weights v2 | send drops 1 reconnects 2": the fault counters
// only when not zero, so the line stays short while nothing goes wrong. lease_id 0 = idle.
std::string worker_status_line(const std::string& id, const WorkerCounters& c, uint64_t lease_id,
                               uint64_t step, uint64_t weights_version);

}  // namespace fishrl
