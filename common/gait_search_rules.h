// The rules of job.gait_search that a per-field range cannot say (counts, min <= max, grid points), checked
// when a config is loaded so that a bad search fails before any episode runs (docs/gait-search.md).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "config.pb.h"

namespace fishrl {

// A field path from RunConfig down, as (field name, index or -1), e.g. {{"job",-1},{"gait_search",-1},
// {"amplitude",2},{"max",-1}}; the loader turns it into FILE:LINE:COL and "job.gait_search.amplitude[2].max".
using FieldPath = std::vector<std::pair<std::string, int>>;

struct RuleProblem {
  FieldPath path;
  std::string message;  // what is wrong and what to do
};

// Largest number of gaits one search may list (the learner holds the list in memory).
inline constexpr uint64_t kMaxGaits = 1000000;

// Every problem of cfg.job.gait_search (and of a GAITS job that lacks one); empty when fine.
std::vector<RuleProblem> gait_search_rules(const RunConfig& cfg);

}  // namespace fishrl
