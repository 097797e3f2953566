// PIPELINE: the paper's study for one reward preference in one learner process: gait search -> BC on the best
// gaits' captured episodes -> PPO from the clone -> deterministic evaluations -> RUN_DIR/summary.md.
#pragma once
#include <memory>
#include <string>

#include "job.h"

namespace fishrl {

// resume: continue what a killed pipeline left in run_dir (finished search gaits and BC kept, PPO from its
// latest checkpoint, evaluations again).
std::unique_ptr<Job> make_pipeline_job(const RunConfig& cfg, const std::string& run_dir, bool resume = false);

}  // namespace fishrl
