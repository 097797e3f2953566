// The seed streams return the seeds the jobs have always used (the episodes, and so every result, depend on
// them), and a spec carries the run's env, chunk size, the policy and the tag.
#include <gtest/gtest.h>

#include "config_load.h"
#include "episode_specs.h"

using namespace fishrl;

TEST(EpisodeSpecs, SeedStreamsKeepTheirFormulas) {
  for (uint64_t seed : {0ull, 1ull, 3ull, 123456789ull})
    for (uint64_t n : {0ull, 1ull, 41ull, 7919ull * 12 + 5}) {
      EXPECT_EQ(episode_seed(SeedStream::kTraining, seed, n), seed * 1000003ull + n);
      EXPECT_EQ(episode_seed(SeedStream::kBcReference, seed, n), seed * 1000003ull + 500009ull + n);
      EXPECT_EQ(episode_seed(SeedStream::kGait, seed, n), seed * 1000003ull + 700001ull + n);
      EXPECT_EQ(episode_seed(SeedStream::kEval, seed, n), seed * 7777ull + n);
    }
  EXPECT_EQ(episode_seed(SeedStream::kTraining, 1, 2), 1000005u);
  EXPECT_EQ(episode_seed(SeedStream::kEval, 3, 0), 23331u);
}

TEST(EpisodeSpecs, ASpecCarriesTheRunsEnvChunkSizePolicyAndTag) {
  const RunConfig cfg =
      parse_config_text("env { pendulum {} max_steps: 50 } network { chunk_frames: 16 }", "specs");
  const auto spec = episode_spec(cfg, network_policy(4, true), 99, "eval");
  EXPECT_EQ(spec.seed(), 99u);
  EXPECT_EQ(spec.env().SerializeAsString(), cfg.env().SerializeAsString());
  EXPECT_EQ(spec.chunk_frames(), 16u);
  EXPECT_EQ(spec.tag(), "eval");
  EXPECT_EQ(spec.policy().network().weights_version(), 4u);
  EXPECT_TRUE(spec.policy().network().deterministic());
}

TEST(EpisodeSpecs, TheJobsPolicyIsItsGaitElseItsFixedPolicy) {
  RunConfig cfg = parse_config_text("env { pendulum {} }", "specs");
  EXPECT_TRUE(job_policy(cfg.job()).has_fixed());
  cfg.mutable_job()->mutable_gait()->add_amplitude(0.1f);
  EXPECT_TRUE(job_policy(cfg.job()).has_gait());
  EXPECT_EQ(gait_policy(cfg.job().gait()).gait().amplitude(0), 0.1f);
}
