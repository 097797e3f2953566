// fishrl-replay's three verbs over a capture file: verify it, export it as CSV, feed it to a learner.
#pragma once
#include <cstdint>
#include <string>

namespace fishrl::replay {

// Prints a report; exit code 0 if the capture is readable (a torn tail is not an error), 1 on corruption.
int verify(const std::string& path);

// One row per frame: episode, attempt, step, obs..., action..., reward, flags, log_prob, weights version,
// reward terms and info keys as further columns.
int export_csv(const std::string& path, const std::string& out);

struct FeedOptions {
  std::string endpoint;
  uint32_t workers = 1;
  double rate_hz = 0;  // frames per second per replay worker; 0 = as fast as possible
  bool loop = false;   // start over at the end of the capture (benchmarks)
  std::string server_key_file,
      key_file;  // CURVE: the learner's .pub and this replayer's .key (both or neither)
};
// Acts as N workers: each lease the learner hands out is answered with the next captured episode.
int feed(const std::string& path, const FeedOptions& opt);

}  // namespace fishrl::replay
