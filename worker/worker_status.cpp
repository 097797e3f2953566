#include "worker_status.h"

#include <fmt/format.h>

#include <utility>

namespace fishrl {

std::string worker_status_line(const std::string& id, const WorkerCounters& c, uint64_t lease_id,
                               uint64_t step, uint64_t weights_version) {
  std::string line = fmt::format("worker {} | episodes {} | ", id, c.episodes);
  line += lease_id ? fmt::format("lease {} step {}", lease_id, step) : std::string("idle");
  line += fmt::format(" | weights v{}", weights_version);
  const std::pair<const char*, uint64_t> faults[] = {{"send drops", c.send_drops},
                                                     {"too large", c.too_large},
                                                     {"reconnects", c.reconnects},
                                                     {"bad msgs", c.bad_messages},
                                                     {"weights rejected", c.weights_rejected},
                                                     {"leases refused", c.leases_refused},
                                                     {"settings rejected", c.settings_rejected}};
  std::string notes;
  for (const auto& [name, n] : faults)
    if (n) notes += fmt::format(" {} {}", name, n);
  if (!notes.empty()) line += " |" + notes;
  return line;
}

}  // namespace fishrl
