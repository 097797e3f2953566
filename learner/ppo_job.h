// PPO in rounds: lease episodes acted by the current weights, collect ppo.num_steps frames (or
// ppo.episodes_per_update episodes), train (on a thread of its own, so the learner keeps serving), publish
// the next weights, repeat. Synchronous by default; with learner.max_policy_lag > 0 episodes keep running
// while the next weights are made.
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
