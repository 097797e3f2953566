// PPO in rounds fixed by the round, not by arrival: round k's episodes (their seeds, and the weights version
// that acts them) are a function of k, its batch is assembled in episode order, and update k trains on it, so
// the same build, config and seed give the same run whatever the number of workers, their timing, or a
// learner SIGKILL and --resume. Synchronous by default (round k acts with the weights update k-1 made);
// learner.max_policy_lag: 1 overlaps rollouts with training at a fixed lag of one version (round k acts with
// the weights update k-2 made, while update k-1 trains); the frames carry the behaviour log-probs.
#pragma once
#include <memory>
#include <string>

#include "job.h"
#include "learner_options.h"  // the options PpoJob builds its learner with

namespace fishrl {

struct PpoJobOptions {
  std::string run_dir;
  bool resume = false;          // continue from the latest checkpoint in run_dir
  std::string init_checkpoint;  // start from these weights (e.g. after BC), optional
};

std::unique_ptr<Job> make_ppo_job(const RunConfig& cfg, const PpoJobOptions& opt);

}  // namespace fishrl
