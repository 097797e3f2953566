// Pendulum-v1 against the golden vector computed from Gymnasium's v1 code.
#include <gtest/gtest.h>

#include "pendulum.h"

using fishrl::Pendulum;

TEST(Pendulum, GoldenSteps) {
  fishrl::PendulumConfig cfg;
  Pendulum p(cfg, 200);
  p.set_state(1.0, 0.5);
  auto obs = p.observation();
  EXPECT_NEAR(obs[0], 0.540302277, 1e-7);
  EXPECT_NEAR(obs[1], 0.841470957, 1e-7);
  EXPECT_NEAR(obs[2], 0.5, 1e-7);
  struct G {
    float u;
    double th, thdot, r;
  };
  const G golden[] = {{2.0f, 1.071555161930, 1.431103238606, -1.029000000000},
                      {-2.0f, 1.161033303140, 1.789562824203, -1.357036113014},
                      {0.7f, 1.290157016527, 2.582474267737, -1.668741841178},
                      {3.0f, 1.470313676099, 3.603133191427, -2.335422461647}};
  for (const auto& g : golden) {
    auto r = p.step(std::span<const float>(&g.u, 1));
    // float32 action 0.7f differs from 0.7 by 1e-8: tolerance 1e-7 covers it, not a model error.
    EXPECT_NEAR(p.theta_rad(), g.th, 1e-7);
    EXPECT_NEAR(p.theta_dot_rad_s(), g.thdot, 1e-7);
    EXPECT_NEAR(r.reward, g.r, 1e-7);
    EXPECT_FALSE(r.terminated);
  }
}

TEST(Pendulum, V1ClipsVelocityBeforeIntegrating) {
  fishrl::PendulumConfig cfg;
  Pendulum p(cfg, 200);
  p.set_state(0.3, 7.9);
  const float u = 2.0f;
  p.step(std::span<const float>(&u, 1));
  EXPECT_NEAR(p.theta_dot_rad_s(), 8.0, 1e-12);
  EXPECT_NEAR(p.theta_rad(), 0.7, 1e-12);  // v0 would give 0.721082
}

TEST(Pendulum, TruncatesAt200AndResetIsSeeded) {
  fishrl::PendulumConfig cfg;
  Pendulum p(cfg, 200), q(cfg, 200);
  auto a = p.reset(42), b = q.reset(42);
  EXPECT_EQ(a, b);
  EXPECT_NE(p.reset(43), a);
  const float u = 0;
  for (int i = 0; i < 199; ++i) EXPECT_FALSE(p.step(std::span<const float>(&u, 1)).truncated);
  EXPECT_TRUE(p.step(std::span<const float>(&u, 1)).truncated);
}

TEST(Pendulum, ZeroTorqueBaselineReturn) {
  // Reference: zero torque scores -1214.7 +- 360 over 2000 episodes (Gymnasium). 400 of ours must land
  // within 3 standard errors of it (sigma/sqrt(400) = 18).
  fishrl::PendulumConfig cfg;
  Pendulum p(cfg, 200);
  double total = 0;
  const int n = 400;
  const float u = 0;
  for (int e = 0; e < n; ++e) {
    p.reset(1000 + e);
    for (int i = 0; i < 200; ++i) total += p.step(std::span<const float>(&u, 1)).reward;
  }
  EXPECT_NEAR(total / n, -1214.7, 3 * 360 / 20.0);
}
