// The job a config's job.mode names, for a learner started without --resume or --eval.
#pragma once
#include <memory>
#include <string>

#include "job.h"

namespace fishrl {

// Throws std::invalid_argument for a mode that has no job.
std::unique_ptr<Job> make_job(const RunConfig& cfg, const std::string& run_dir);

}  // namespace fishrl
