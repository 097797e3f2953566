#include "episode_specs.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace fishrl {

uint64_t episode_seed(SeedStream stream, uint64_t run_seed, uint64_t n) {
  switch (stream) {
    case SeedStream::kTraining:
      return run_seed * 1000003ull + n;
    case SeedStream::kBcReference:
      return run_seed * 1000003ull + 500009ull + n;
    case SeedStream::kGait:
      return run_seed * 1000003ull + 700001ull + n;
    case SeedStream::kEval:
      return run_seed * 7777ull + n;
  }
  throw std::invalid_argument("episode_seed: unknown seed stream " + std::to_string(int(stream)));
}

wire::PolicySpec job_policy(const JobConfig& job) {
  wire::PolicySpec p;
  if (job.has_gait())
    *p.mutable_gait() = job.gait();
  else
    *p.mutable_fixed() = job.fixed_policy();
  return p;
}

wire::PolicySpec gait_policy(const TrigGait& gait) {
  wire::PolicySpec p;
  *p.mutable_gait() = gait;
  return p;
}

wire::PolicySpec network_policy(uint64_t weights_version, bool deterministic) {
  wire::PolicySpec p;
  p.mutable_network()->set_weights_version(weights_version);
  p.mutable_network()->set_deterministic(deterministic);
  return p;
}

wire::EpisodeSpec episode_spec(const RunConfig& cfg, wire::PolicySpec policy, uint64_t seed,
                               const std::string& tag) {
  wire::EpisodeSpec spec;
  spec.set_seed(seed);
  *spec.mutable_env() = cfg.env();
  *spec.mutable_policy() = std::move(policy);
  spec.set_chunk_frames(cfg.network().chunk_frames());
  spec.set_tag(tag);
  return spec;
}

}  // namespace fishrl
