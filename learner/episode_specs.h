// The episodes jobs ask workers to run: one builder of EpisodeSpecs (the run's env and chunk size, a policy,
// a seed, a tag) and the named seed streams every job draws its seeds from.
#pragma once
#include <cstdint>
#include <string>

#include "config.pb.h"
#include "wire.pb.h"

namespace fishrl {

// Each kind of episode draws its seeds from a stream of its own, offset from the others, so that a BC
// reference, a gait or an evaluation does not repeat a training episode's seed. The seeds pick the episodes a
// run's results come from: changing a formula changes every result after it.
enum class SeedStream {
  kTraining,     // rollouts and PPO:           run seed * 1000003 + n
  kBcReference,  // BC's reference episodes:    run seed * 1000003 + 500009 + n
  kGait,         // the gait search, n = gait:  run seed * 1000003 + 700001 + n
  kEval,         // deterministic evaluations:  run seed * 7777 + n
};

// The seed of the n-th episode of `stream` in a run with seed `run_seed`.
uint64_t episode_seed(SeedStream stream, uint64_t run_seed, uint64_t n);

// The policy the config's job names for its own episodes: job.gait if it has one, else job.fixed_policy.
wire::PolicySpec job_policy(const JobConfig& job);
wire::PolicySpec gait_policy(const TrigGait& gait);
// A learner-trained network by its wire weights version; deterministic acts with the mean (evaluations).
wire::PolicySpec network_policy(uint64_t weights_version, bool deterministic);

// An episode of cfg's env with cfg.network.chunk_frames, acted by `policy`, tagged for the logs and
// episodes.csv ("rollout", "ppo", "eval", ...).
wire::EpisodeSpec episode_spec(const RunConfig& cfg, wire::PolicySpec policy, uint64_t seed,
                               const std::string& tag);

}  // namespace fishrl
