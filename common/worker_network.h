// The network settings a worker shares with its learner: heartbeat interval and liveness, reconnect back-off
// bounds, the largest message. Their one source is the learner's config (network.* in proto/config.proto):
// the learner puts them in every Heartbeat it sends, and a worker uses the schema's defaults only until the
// first one arrives, so the two sides of a run never time each other out on two sets of numbers.
#pragma once
#include <chrono>
#include <string>

#include "config.pb.h"

namespace fishrl {

// The fields of `net` a worker needs, and nothing else: the bind address, the learner's own limits and any
// secret a later config holds stay on the learner.
NetworkConfig worker_network(const NetworkConfig& net);

// Empty if `net` passes the checks a config file gets (every range in proto/config.proto and the cross-field
// rules), else what is wrong, on one line: a worker judges what a learner sends by the same rules.
std::string check_worker_network(const NetworkConfig& net);

// "heartbeat 200 ms x 3, reconnect back-off 100-1000 ms, messages up to 67108864 bytes", for log lines.
std::string describe_worker_network(const NetworkConfig& net);

// Silence from the other side longer than this means it is gone: heartbeat_liveness x heartbeat_interval_ms.
inline std::chrono::milliseconds silence_limit(const NetworkConfig& net) {
  return std::chrono::milliseconds(uint64_t(net.heartbeat_interval_ms()) * net.heartbeat_liveness());
}

}  // namespace fishrl
