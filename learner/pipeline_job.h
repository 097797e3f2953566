// PIPELINE: the paper's study for one reward preference in one learner process: gait search -> BC on the best
// gaits' captured episodes -> PPO from the clone -> deterministic evaluations -> RUN_DIR/summary.md.
#pragma once
#include <memory>
#include <string>

#include "job.h"

namespace fishrl {

std::unique_ptr<Job> make_study_pipeline_job(const RunConfig& cfg, const std::string& run_dir);

}  // namespace fishrl
