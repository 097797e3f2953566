// Behaviour cloning as a job: reference episodes (from capture files, or leased to workers with a
// reference policy) -> MSE fit of the policy mean -> checkpoint RUN_DIR/bc/. The pipeline job
// (pipeline_job.h) then runs PPO from those weights (the paper's PT* variants).
#pragma once
#include <memory>
#include <string>

#include "job.h"

namespace fishrl {

std::unique_ptr<Job> make_bc_job(const RunConfig& cfg, const std::string& run_dir);

}  // namespace fishrl
