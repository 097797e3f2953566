// The paper's reward and penalties (appendix B) against hand-computed values, including each zero region.
#include <gtest/gtest.h>

#include <cmath>

#include "fish/reward.h"

using namespace fishrl::fish;

TEST(Reward, Symlog) {
  EXPECT_EQ(symlog(0.0), 0.0);
  EXPECT_NEAR(symlog(std::exp(1.0) - 1), 1.0, 1e-15);
  EXPECT_NEAR(symlog(-(std::exp(2.0) - 1)), -2.0, 1e-15);
  EXPECT_NEAR(symlog(1e-8), 1e-8, 1e-16);  // linear near zero
}

TEST(Reward, PosturePenaltyZeroInsideAndLinearOutside) {
  EXPECT_DOUBLE_EQ(posture_penalty({10, -15, 30}), 0.0);
  EXPECT_DOUBLE_EQ(posture_penalty({20, 20, 35}), 0.0);    // edge of the region
  EXPECT_DOUBLE_EQ(posture_penalty({25, 0, -40}), -10.0);  // 75 - 25 - 20 - 40
  EXPECT_DOUBLE_EQ(posture_penalty({-30, 21, 0}), -11.0);  // 75 - 30 - 21 - 35
}

TEST(Reward, AccelerationPenalty) {
  EXPECT_DOUBLE_EQ(accel_penalty({0.01, 0.02, 0.0}), 0.0);
  EXPECT_NEAR(accel_penalty({0.05, -0.05, 0.05}), 0.0, 1e-15);
  EXPECT_NEAR(accel_penalty({0.1, 0, 0}), -0.5, 1e-14);          // 10 (0.15 - 0.1 - 0.05 - 0.05)
  EXPECT_NEAR(accel_penalty({-0.06, 0.06, 0.06}), -0.3, 1e-14);  // 10 (0.15 - 0.18)
}

TEST(Reward, LateralPenalty) {
  EXPECT_DOUBLE_EQ(lateral_penalty(3), 0.0);
  EXPECT_DOUBLE_EQ(lateral_penalty(-5), 0.0);
  EXPECT_DOUBLE_EQ(lateral_penalty(-7), -2.0);
}

TEST(Reward, StepRewardCombinesTheTerms) {
  RewardParams p;
  p.alpha = 2;
  p.s_thrust = 10;
  p.beta = 0.5;
  p.s_work = 4;
  const double e1 = std::exp(1.0) - 1;
  auto r = step_reward(p, 10 * e1, 4 * e1, {0, 0, 0}, {0, 0, 0}, 0, false);
  EXPECT_NEAR(r.thrust, 20.0, 1e-12);  // 2 * 10 * symlog(e - 1)
  EXPECT_NEAR(r.work, -2.0, 1e-12);    // -0.5 * 4 * symlog(e - 1)
  EXPECT_EQ(r.posture, 0.0);
  EXPECT_EQ(r.early, 0.0);
  EXPECT_NEAR(r.total(), 18.0, 1e-12);
  auto s = step_reward(p, 10 * e1, 4 * e1, {25, 0, -40}, {0.1, 0, 0}, -7, true);
  EXPECT_NEAR(s.total(), 20 - 2 - 10 - 0.5 - 2 - 100, 1e-12);
  // Negative thrust (drag) is penalised symmetrically.
  EXPECT_NEAR(step_reward(p, -10 * e1, 0, {0, 0, 0}, {0, 0, 0}, 0, false).thrust, -20.0, 1e-12);
}
