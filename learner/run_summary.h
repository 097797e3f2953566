// RUN_DIR/summary.md, summary.json and summary.csv of a pipeline: the best trig gait of the search (of its
// first stage, and of the first stage and the optimiser: the equal budget), the BC start and the final PPO
// policy, each evaluated deterministically on the same episode, and the gaps.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "config.pb.h"

namespace fishrl {

struct EvalResult {
  std::string label;                      // "best trig gait", "best trig gait (equal budget)", "PPO final"...
  std::string what;                       // the gait's parameters or the checkpoint file
  double ret = 0;                         // episode return on the config's reward
  std::map<std::string, double> metrics;  // ct, cl, cp, eta, st ...
  uint32_t steps = 0;
  std::string early_stop;
  std::string failed;       // why the evaluation has no result (its episodes were abandoned); empty if it has
  uint32_t resolution = 0;  // cells per L* the evaluation ran at; 0: the run's own (training) grid
};

struct StageTime {
  std::string stage;
  double wall_s = 0;
};

// Writes the three files; returns the path of summary.md. Throws std::runtime_error if it cannot write.
std::string write_run_summary(const std::string& run_dir, const RunConfig& cfg,
                              const std::vector<EvalResult>& results, const std::vector<StageTime>& times);

}  // namespace fishrl
