// PPO learns Pendulum-v1 in-process (learner + worker-side runtime exchanging weight blobs), on a small
// budget that still tells learning from chance: a random policy scores about -1230 per episode (reference
// notes 1.7), the mean of the last 20 episodes must beat -700 (the full 200k-step bar is tools/ppo_pendulum).
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include "pendulum_loop.h"

using fishrl::PolicyConfig;

TEST(PendulumPpo, MlpLearnsFarBeyondChance) {
  auto opt = fishrl::ppo_pendulum::recommended(PolicyConfig::MLP);
  opt.total_steps = 50 * 1024;
  opt.seed = 1;
  auto res = fishrl::ppo_pendulum::run(opt);
  ASSERT_FALSE(res.curve.empty());
  const double first = fishrl::ppo_pendulum::mean_last(
      std::vector<double>(res.episode_returns.begin(), res.episode_returns.begin() + 10), 10);
  spdlog::info("pendulum MLP: first 10 episodes {:.1f}, last 20 {:.1f}, {} episodes, {:.1f} s", first,
               res.mean_return_last20, res.episode_returns.size(), res.seconds);
  EXPECT_LT(first, -900.0);                   // it starts at chance ...
  EXPECT_GT(res.mean_return_last20, -700.0);  // ... and learns
  for (const auto& it : res.curve) EXPECT_LT(it.stats.first_minibatch_max_abs_ratio_minus_1, 1e-3);
}
