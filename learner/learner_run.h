// What every learner executable does around its job: serve it until done or SIGINT/SIGTERM, and turn errors
// into an exit code. fishrl-learner and fishrl-gaits differ only in how they choose the job.
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "config.pb.h"
#include "job.h"

namespace fishrl {

// Runs a LearnerDaemon for `job` in `run_dir` with SIGINT/SIGTERM asking it to stop cleanly; returns its exit
// code. Setup errors propagate (see guarded_main).
int serve_job(const RunConfig& cfg, const std::string& run_dir, std::unique_ptr<Job> job);

// The environment's own checks that need no solver (a fish config's grid, placement and sensors): a config
// the workers' environment would refuse is refused here, as a ConfigError, before any episode is leased.
void check_env_config(const RunConfig& cfg);

// Runs `body`, logging what it throws: exit code 2 for a bad config (ConfigError) or a run dir refused
// (RunDirError), neither of which a restart would cure; 1 for any other error.
int guarded_main(const std::function<int()>& body);

}  // namespace fishrl
