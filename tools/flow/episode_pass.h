// One run of the episode, step by step, keeping what every analysis needs per control step (pose, power
// split, work, forces) and letting the caller look at the flow after each step (snapshots, wake lines).
#pragma once
#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "episode_source.h"
#include "fish/fish_env.h"

namespace fishrl::flow {

struct StepRecord {
  uint32_t step = 0;
  double t = 0;  // episode time at the end of the step, (step + 1) * control_dt
  fish::State q;
  fish::FishEnv::PowerSplit power;  // per link, into the fluid, at the end of the step
  std::array<double, 3> work{};     // per link: the solver's integral of P over the step's sub-steps
  double thrust = 0, lateral = 0;   // step means of -F_x and F_y on the body
  double reward = 0;
};

struct EpisodeTrace {
  double control_dt = 0;
  std::vector<StepRecord> steps;
  double episode_return = 0;
  std::string early_stop;  // empty unless the episode ended early
  std::map<std::string, double> metrics;
};

// Called after every step with its record and the environment (flow and state at the step's end).
using StepHook = std::function<void(const StepRecord&, const fish::FishEnv&)>;

// Resets the environment and the policy with the config's seed and runs to the end. The same source run twice
// gives the same trace: the solver is deterministic and the policy acts with its mean (or is a gait).
EpisodeTrace run_episode_pass(tools::EpisodeSource& src, fish::FishEnv& env, const StepHook& hook = {});

}  // namespace fishrl::flow
