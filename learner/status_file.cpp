#include "status_file.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

namespace fishrl {

namespace {

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

// -1 (unknown) prints as null, so a reader need not know the convention.
nlohmann::ordered_json maybe(double v) {
  return v < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(v);
}

}  // namespace

std::string status_json(const RunStatus& s) {
  auto workers = nlohmann::ordered_json::array();
  for (const auto& w : s.workers)
    workers.push_back({{"id", w.id},
                       {"host", w.host},
                       {"pid", w.pid},
                       {"connected", w.connected},
                       {"busy", w.busy},
                       {"episodes", w.episodes},
                       {"last_seen_s_ago", w.last_seen_s_ago},
                       {"lost", w.lost},
                       {"reissued", w.reissued}});
  const nlohmann::ordered_json j = {{"updated", utc_now()},
                                    {"run", s.run},
                                    {"job", s.job},
                                    {"stage", s.stage},
                                    {"status", s.line},
                                    {"progress", maybe(s.progress)},
                                    {"eta_s", maybe(s.eta_s)},
                                    {"frames_per_s", s.frames_per_s},
                                    {"uptime_s", s.uptime_s},
                                    {"episodes_accepted", s.episodes_accepted},
                                    {"frames_accepted", s.frames_accepted},
                                    {"episodes_abandoned", s.episodes_abandoned},
                                    {"leases_in_flight", s.leases_in_flight},
                                    {"leases_queued", s.leases_queued},
                                    {"reissued", s.reissued},
                                    {"workers_lost", s.workers_lost},
                                    {"bad_messages", s.bad_messages},
                                    {"chunks_dropped", s.chunks_dropped},
                                    {"send_failures", s.send_failures},
                                    {"longest_loop_gap_s", s.longest_loop_gap_s},
                                    {"workers", workers}};
  return j.dump(1);
}

bool write_status_file(const std::string& path, const RunStatus& s) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return false;
    out << status_json(s) << "\n";
    if (!out.flush()) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace fishrl
