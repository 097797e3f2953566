// PPO in synchronous rounds: lease episodes acted by the current weights, collect ppo.num_steps frames,
// train (on a thread of its own, so the learner keeps serving), publish the next weights, repeat.
// Also the evaluation job: deterministic episodes of a checkpoint, reported as JSON.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "job.h"
#include "ppo_learner.h"

namespace fishrl {

struct PpoJobOptions {
  std::string run_dir;
  bool resume = false;          // continue from the latest checkpoint in run_dir
  std::string init_checkpoint;  // start from these weights (e.g. after BC), optional
};

// The learner options a config implies: policy, PPO and BC settings, the environment's shape and action box.
ppo::LearnerOptions learner_options(const RunConfig& cfg);

std::unique_ptr<Job> make_ppo_job(const RunConfig& cfg, const PpoJobOptions& opt);

// Runs `episodes` deterministic (mean-action) episodes of the checkpoint and prints one JSON object with
// their returns and physics to stdout when done; if any was abandoned, the JSON names them and says the
// evaluation failed, and so does the learner's exit code.
// With `on_done`, the summaries and the failure (empty if every episode ran) go to it (on shutdown) instead.
using EvalDone = std::function<void(const std::vector<wire::EpisodeSummary>&, const std::string& failure)>;
std::unique_ptr<Job> make_eval_job(const RunConfig& cfg, const std::string& checkpoint, uint32_t episodes,
                                   EvalDone on_done = {});

}  // namespace fishrl
