// The fish's physics that the reward and the gait search rest on: a thrust-producing trig gait swims (C_T >
// 0) and keeps the sign from 48 to 96 cells per length; the reward's terms are the paper's formulas applied
// to the step's impulse and work in the reward's units.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "acting_policy.h"
#include "fish/fish_env.h"
#include "fish/reward.h"

using namespace fishrl;
using fish::symlog;

namespace {

// Trunk and tail flapping in phase at f = 1 (St = L*/(T U) = 1): the tail's angle amplitude 0.03 / (omega dt)
// = 0.48 rad (27 degrees), the trunk's 0.32 rad, both centred on 0 (a phase p != 0, pi in the action would
// offset the integrated angle by A sin(p) / (omega dt) and make the fish swim askew).
TrigGait thrust_gait() {
  TrigGait g;
  for (double a : {0.0, 0.02, 0.03, 0.0}) g.add_amplitude(a);
  for (int i = 0; i < 4; ++i) g.add_phase(0.0);
  g.set_omega(2 * std::numbers::pi);
  return g;
}

// The benchmarks' slow gait (tools/bench/thrust_gait.h): tail at 0.03, trunk at 0.01, f = 1.5. Its thrust is
// a small difference of pressure thrust and drag, so an error of the flow shows in it first.
TrigGait slow_gait() {
  TrigGait g;
  for (double a : {0.0, 0.01, 0.03, 0.0}) g.add_amplitude(a);
  for (int i = 0; i < 4; ++i) g.add_phase(0.0);
  g.set_omega(2 * std::numbers::pi * 1.5);
  return g;
}

std::map<std::string, double> swim(int resolution, int periods, const TrigGait& trig = thrust_gait(),
                                   FishConfig c = {}) {
  c.set_resolution(resolution);
  c.set_spin_up_time(1.0);
  const double f = trig.omega() / (2 * std::numbers::pi);
  const auto steps = uint32_t(std::lround((periods + 1) / f / 0.01));  // dt = 0.01, 1 transient period
  fish::FishEnv env(c, steps);
  auto obs = env.reset(1);
  auto gait = make_trig_gait(trig, 4, env.action_low(), env.action_high());
  for (uint32_t n = 0; n < steps; ++n) {
    const StepResult r = env.step(gait->act(obs, n, n * 0.01).action);
    EXPECT_FALSE(r.terminated) << r.early_stop;
    obs = r.obs;
  }
  return env.episode_metrics();
}

}  // namespace

TEST(FishPhysics, ThrustGaitSwimsAndKeepsTheSignFrom48To96Cells) {
  for (int res : {48, 96}) {
    auto m = swim(res, 2);
    std::printf("thrust gait, %d cells/L*: C_T %.4f C_P %.4f eta %.4f C_L %.4f St %.3f (%g periods)\n", res,
                m["ct"], m["cp"], m["eta"], m["cl"], m["st"], m["window_periods"]);
    EXPECT_GT(m["ct"], 0) << res << " cells per length";
    EXPECT_GT(m["cp"], 0);                // a swimming fish works on the fluid
    EXPECT_LT(m["eta"], 1);               // Froude efficiency is below 1
    EXPECT_NEAR(m["st"], 1.0, 0.01);      // the gait's own frequency, found from the motion
    EXPECT_EQ(m["window_periods"], 2.0);  // 3 periods recorded, the first left out
  }
}

// The pressure solve stops at a tolerance; what it leaves must not bias the thrust. Session 12's solve (plain
// V-cycles to an rms residual of 1e-4) left it in the BDIM band and read this gait's C_T 7.7 % low at 48
// cells (11 % at 96); the default (Krylov to 2e-5) is within 0.1 % of a solve to 1e-6 (docs/cfd.md, "The
// solve's tolerance and its bias"). 1 % is a tenth of the 48 -> 96 cells refinement step of this gait.
TEST(FishPhysics, TheDefaultPressureSolveGivesTheConvergedThrust) {
  FishConfig tight, old;
  tight.set_poisson_tol(1e-6);
  old.set_poisson_tol(1e-4);
  old.set_poisson_krylov(false);
  auto d = swim(48, 3, slow_gait());
  auto t = swim(48, 3, slow_gait(), tight);
  auto o = swim(48, 3, slow_gait(), old);
  std::printf(
      "slow gait, 48 cells: C_T %.4f (default) %.4f (tol 1e-6) %.4f (V-cycles, 1e-4); eta %.4f %.4f %.4f\n",
      d["ct"], t["ct"], o["ct"], d["eta"], t["eta"], o["eta"]);
  EXPECT_NEAR(d["ct"] / t["ct"], 1.0, 0.01);
  EXPECT_NEAR(d["eta"] / t["eta"], 1.0, 0.01);
  EXPECT_GT(std::abs(o["ct"] / t["ct"] - 1.0), 0.03);  // the test sees the bias it guards against
}

// r_thrust = alpha s_I symlog(I n^2 / s_I), r_work = -beta s_W symlog(W n^2 / s_W) with n =
// reward_length_cells, I and W the step's impulse and work (the frame's thrust and power times dt).
TEST(FishPhysics, RewardTermsAreThePaperFormulasInRewardUnits) {
  FishConfig c;
  c.set_resolution(16);
  c.set_spin_up_time(0.3);
  c.set_alpha(0.7);
  c.set_beta(1.3);
  fish::FishEnv env(c, 60);
  auto obs = env.reset(1);
  auto gait = make_trig_gait(thrust_gait(), 4, env.action_low(), env.action_high());
  const double n2 = 96.0 * 96.0, dt = 0.01;
  for (uint32_t n = 0; n < 60; ++n) {
    const StepResult r = env.step(gait->act(obs, n, n * dt).action);
    obs = r.obs;
    const double I = r.info.at("thrust") * dt * n2, W = r.info.at("power") * dt * n2;
    // The frame stores float: the terms agree to float precision of the inputs.
    EXPECT_NEAR(r.reward_terms.at("thrust"), 0.7 * 75 * symlog(I / 75), 1e-5 * (1 + std::abs(I)));
    EXPECT_NEAR(r.reward_terms.at("work"), -1.3 * 1000 * symlog(W / 1000), 1e-5 * (1 + std::abs(W)));
    double sum = 0;
    for (auto& [k, v] : r.reward_terms) sum += v;
    EXPECT_NEAR(sum, r.reward, 1e-4 * (1 + std::abs(r.reward)));
  }
}

// A flow that leaves the solver's limits ends the episode with its reason, and nothing non-finite reaches
// the frame: the learner rejects non-finite frames, and a rerun of the same episode would diverge again.
TEST(FishPhysics, DivergedFlowStopsEarlyWithFiniteFrames) {
  FishConfig c;
  c.set_resolution(16);
  c.set_spin_up_time(0.3);
  c.set_velocity_limit(1.5);  // above the spin-up flow (~1.2 U), below what the flapping tail makes
  fish::FishEnv env(c, 200);
  env.reset(1);
  const float flap[4] = {0.f, 0.03f, 0.03f, 0.03f};
  StepResult r;
  int n = 0;
  do {
    r = env.step(flap);
    ++n;
    EXPECT_TRUE(std::isfinite(r.reward));
    for (auto& [k, v] : r.info) EXPECT_TRUE(std::isfinite(v)) << k;
    for (auto& [k, v] : r.reward_terms) EXPECT_TRUE(std::isfinite(v)) << k;
    for (float v : r.obs) EXPECT_TRUE(std::isfinite(v));
  } while (!r.terminated && n < 200);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.early_stop, "flow: velocity-limit");
  EXPECT_EQ(r.info.at("thrust"), 0.f);  // the stopped step's loads are dropped, not passed on
  EXPECT_EQ(r.info.at("power_rot_2"), 0.f);
  EXPECT_EQ(r.reward_terms.at("early"), -100.f);
  for (auto& [k, v] : env.episode_metrics()) EXPECT_TRUE(std::isfinite(v)) << k;
}

// A step's impulse and work enter the reward clipped to the paper's ranges (|I_x| <= 150, |W| <= 2000 reward
// units), and the episode goes on. Forced here by measuring the reward in a 10^4-cell grid's units.
TEST(FishPhysics, ImpulseBeyondThePapersRangeIsClippedToIt) {
  FishConfig c;
  c.set_resolution(16);
  c.set_spin_up_time(0.3);
  c.set_reward_length_cells(1e4);  // the straight fish's drag impulse alone is ~ -2.5e4 reward units a step
  fish::FishEnv env(c, 50);
  env.reset(1);
  const float still[4] = {0, 0, 0, 0};
  const StepResult r = env.step(still);
  EXPECT_FALSE(r.terminated) << r.early_stop;
  EXPECT_LT(r.info.at("thrust") * 1e8 * c.control_dt(), -150);  // the raw impulse is far beyond the range
  EXPECT_NEAR(r.reward_terms.at("thrust"), -75 * std::log(3.0), 1e-4);  // s_I symlog(-150 / s_I), alpha 1
}
