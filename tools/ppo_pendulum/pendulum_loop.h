// In-process PPO on Gymnasium Pendulum-v1: the learner (PpoLearner) and a worker-side PolicyRuntime in one
// loop, exchanging weights as blobs exactly as the daemons do. Synchronous rounds of ppo.num_steps frames; an
// episode cut by the end of a round continues in the next one (fragment end: bootstrap, history carried
// over).
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "config.pb.h"
#include "update_stats.h"

namespace fishrl::ppo_pendulum {

struct Options {
  PolicyConfig policy;
  PpoConfig ppo;
  uint64_t total_steps = 200000;
  uint64_t seed = 1;
};

struct Iteration {
  uint64_t global_step = 0;
  uint64_t episodes = 0;
  double mean_return_last20 = 0;  // stochastic policy, as CleanRL's charts/episodic_return
  double seconds = 0;             // wall time since the start
  ppo::UpdateStats stats;
};

struct Result {
  std::vector<double> episode_returns;
  std::vector<Iteration> curve;
  double mean_return_last20 = 0;
  double seconds = 0;
};

// Returns the mean of the last n values (all if fewer).
double mean_last(const std::vector<double>& v, size_t n);

// on_iteration (optional) is called after every update.
Result run(const Options& opt, const std::function<void(const Iteration&)>& on_iteration = {});

// The configuration this project found to solve Pendulum-v1 in 200k steps (docs/learning.md).
Options recommended(PolicyConfig::Arch arch);

}  // namespace fishrl::ppo_pendulum
