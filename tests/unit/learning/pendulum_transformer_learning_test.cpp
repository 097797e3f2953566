// PPO with the transformer policy learns Pendulum-v1 in-process, on a small budget that tells learning from
// chance (random policy about -1230; the mean of the last 20 episodes must beat -700). About 45 s on one
// core, hence labelled integration; the full 200k-step bar is tools/ppo_pendulum.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include "pendulum_loop.h"

using fishrl::PolicyConfig;

TEST(PendulumPpo, TransformerLearnsFarBeyondChance) {
  auto opt = fishrl::ppo_pendulum::recommended(PolicyConfig::TRANSFORMER);
  opt.total_steps = 50 * 1024;
  opt.seed = 1;
  auto res = fishrl::ppo_pendulum::run(opt);
  spdlog::info("pendulum transformer: last 20 {:.1f}, {} episodes, {:.1f} s", res.mean_return_last20,
               res.episode_returns.size(), res.seconds);
  EXPECT_GT(res.mean_return_last20, -700.0);
  for (const auto& it : res.curve) EXPECT_LT(it.stats.first_minibatch_max_abs_ratio_minus_1, 1e-3);
}
