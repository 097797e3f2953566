// What one local episode is run with, from the command line: a RunConfig (with an optional resolution
// override) and either a trig gait or a trained policy acting deterministically (the policy mean, as
// `fishrl-learner --eval` does). Shared by fishrl-episode and fishrl-flow so both read the same options.
#pragma once
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "acting_policy.h"
#include "config.pb.h"
#include "env.h"

namespace fishrl::tools {

struct EpisodeOptions {
  std::string config;
  uint32_t resolution = 0;       // 0: keep env.fish.resolution
  double cfl = 0;                // 0: keep env.fish.cfl (a time-step refinement check halves it)
  double blend_tau = -1;         // < 0: keep env.fish.blend_tau
  std::string blend_integrator;  // empty: keep env.fish.blend_integrator
  unsigned min_substeps = 0;     // 0: keep env.fish.min_substeps
  std::string gait;              // A1,A2,A3,A4,OMEGA,P1,P2,P3,P4
  std::string checkpoint;        // checkpoint file, run directory or weights blob
  std::string actions;           // an action file (action_file.h)
  int threads = 1;               // flow-solver threads (the policy stays on one: policy::set_torch_threads)
};

// Adds --config, --resolution, --cfl, --min-substeps, --blend-tau, --blend-integrator, --threads, --gait,
// --checkpoint and --actions (one of the last three is required: checked by make_episode_source, so the
// message can say which).
void add_episode_options(CLI::App& app, EpisodeOptions& o);

struct EpisodeSource {
  RunConfig cfg;  // as loaded, with the resolution and cfl overrides applied
  std::unique_ptr<Env> env;
  std::unique_ptr<ActingPolicy> policy;
  std::optional<TrigGait> gait;  // set when a trig gait drives the episode (its omega fixes the period)
  std::string policy_name;       // "gait", "actions" or the checkpoint path, for reports
};

// Loads the config, builds the environment and the policy. Throws std::invalid_argument or
// std::runtime_error with a message naming the option at fault (bad numbers, missing files, both or neither
// of --gait, --checkpoint and --actions, a checkpoint of another architecture).
EpisodeSource make_episode_source(const EpisodeOptions& o);

// The gait's nine numbers as a TrigGait (amplitudes, omega, phases); throws std::invalid_argument.
TrigGait parse_gait(const std::string& text);

}  // namespace fishrl::tools
