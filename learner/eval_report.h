// The JSON object an evaluation (fishrl-learner --eval) prints: the checkpoint, each episode's return and
// physics, the episodes that were abandoned and whether the evaluation failed.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "wire.pb.h"

namespace fishrl {

struct EvalReport {
  std::string checkpoint;
  uint64_t weights_version = 0;
  std::vector<wire::EpisodeSummary> results;
  std::vector<std::pair<uint64_t, std::string>> abandoned;  // episode id, reason
  std::string failed;                                       // empty when every episode ran
};

// One line (no newline at the end): {"checkpoint", "weights_version", "episodes", "mean_return", "results":
// [{"episode_id", "return", "steps", "early_stop" (null if none), one member per metric}], "abandoned":
// [{"episode_id", "reason"}], "failed" (null if none)}.
std::string eval_report_json(const EvalReport& r);

}  // namespace fishrl
