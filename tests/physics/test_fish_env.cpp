// The fish environment on the 16-cells-per-length grid: a straight fish held still feels drag and, by
// symmetry, no mean lateral force; a gait beyond the hard limits stops early with its reason.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fish/fish_env.h"
#include "fish/fish_geometry.h"

using namespace fishrl;

static FishConfig test_config() {
  FishConfig c;
  c.set_resolution(16);
  c.set_spin_up_time(1.0);
  return c;
}

// The solver is mirror-symmetric about the centre line (tests/physics/test_fish_symmetry.cpp), so the
// straight fish's C_L is round-off, ~1e-7 at t = 2. (It was 0.035 at 16 cells and 0.014 at 32 while the
// foil's distance function gave its chord line the upper side's normal; see docs/cfd.md.) 1e-3 leaves a
// hundredfold margin for round-off grown by the wake's instability and catches any first-order asymmetry.
TEST(FishEnv, StraightFishHeldStillHasDragAndNoMeanLift) {
  FishConfig c = test_config();
  fish::FishEnv env(c, 100);
  auto obs = env.reset(1);
  ASSERT_EQ(int(obs.size()), 20);
  const float zero[4] = {0, 0, 0, 0};
  StepResult r;
  for (int i = 0; i < 100; ++i) {
    r = env.step(zero);
    ASSERT_FALSE(r.terminated) << r.early_stop;
  }
  EXPECT_TRUE(r.truncated);
  auto m = env.episode_metrics();
  std::printf("straight fish, 16 cells/L*: C_T %.4f C_L %.3g C_P %.3g\n", m["ct"], m["cl"], m["cp"]);
  EXPECT_LT(m["ct"], 0);               // net drag
  EXPECT_LT(std::abs(m["cl"]), 1e-3);  // symmetric body, symmetric flow
  EXPECT_NEAR(m["cp"], 0.0, 1e-6);     // a body at rest puts no power into the fluid
  for (float v : r.obs) EXPECT_TRUE(std::isfinite(v));
}

TEST(FishEnv, GaitBeyondTheHardLimitStopsEarlyWithItsReason) {
  FishConfig c = test_config();
  c.set_spin_up_time(0.2);
  c.set_theta_limit_deg(10);
  fish::FishEnv env(c, 1000);
  env.reset(1);
  const float tail_up[4] = {0, 0, 0.03f, 0};  // 0.03 rad per step: passes 10 degrees after 6 steps
  StepResult r;
  int n = 0;
  do {
    r = env.step(tail_up);
    ++n;
  } while (!r.terminated && n < 100);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(n, 6);
  EXPECT_EQ(r.early_stop, "link 3 angle beyond limit");
  EXPECT_EQ(r.reward_terms.at("early"), -100.f);
}

// The domain's free-slip walls are not open water: a fish heaving into one stops when its surface is within
// wall_clearance (0.25 L*) of it. Straight fish at the centre of a 3 L* wide domain, half thickness 0.06 L*:
// the gap is 1.44 L* - n 0.03 L / 3, below 0.25 L* after 119 steps of dy = -0.03 L (float 0.03 is a hair
// under), so step 120 stops, long before the paper's |y| > 5 L penalty (outside this domain) would act.
TEST(FishEnv, HeavingIntoTheWallStopsAtTheClearance) {
  FishConfig c = test_config();
  c.set_spin_up_time(0.2);
  fish::FishEnv env(c, 1000);
  env.reset(1);
  const float down[4] = {0, 0, 0, -0.03f};
  StepResult r;
  int n = 0;
  do {
    r = env.step(down);
    ++n;
    for (float v : r.obs) ASSERT_TRUE(std::isfinite(v)) << "step " << n;
  } while (!r.terminated && n < 200);
  EXPECT_EQ(r.early_stop, "body within wall_clearance of the domain boundary");
  EXPECT_EQ(n, 120);
  EXPECT_NEAR(env.state().y_links, -3.6, 1e-5);
}

// Froude efficiency cannot exceed 1: the thrust work (U = 1) is at most the work the body puts into the
// fluid. A chatter at the control rate (every link +-0.03 per step, alternating; TPPO learned it on this
// grid) was credited with C_T 1.35 at C_P 0.02 (eta 65) while the load integral took the previous sub-step's
// pressure on the re-posed body (flow.cpp, accumulate_loads). It must cost at least the work of its thrust,
// and with the quick config's beta it must not pay.
TEST(FishEnv, AChatterAtTheControlRateCostsMoreWorkThanItsThrustYields) {
  FishConfig c = test_config();
  c.set_spin_up_time(0.3);
  c.set_beta(0.05);
  fish::FishEnv env(c, 100);
  env.reset(1);
  StepResult r;
  double ret = 0, thrust = 0, work = 0;
  int n = 0;
  do {
    const float s = n % 2 ? 1.f : -1.f;
    const float a[4] = {-0.0297f * s, -0.0278f * s, -0.0071f * s, 0.0298f * s};
    r = env.step(a);
    ret += r.reward;
    if (n >= 25) thrust += r.info["thrust"], work += r.info["power"];  // after the start-up
    ++n;
  } while (!r.terminated && !r.truncated);
  std::printf("chatter: %d steps, return %.1f, mean thrust %.3f, mean power %.3f (eta %.4f) %s\n", n, ret,
              thrust / (n - 25), work / (n - 25), thrust / work, r.early_stop.c_str());
  EXPECT_GT(work, thrust);
  EXPECT_LT(ret, 0);
}

TEST(FishEnv, AClearanceTheStraightFishBreaksIsAConfigError) {
  FishConfig c = test_config();
  c.set_wall_clearance(1.5);
  try {
    fish::FishEnv env(c, 10);
    FAIL() << "accepted a clearance wider than the domain allows";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("env.fish.wall_clearance"), std::string::npos) << e.what();
  }
}

// Energy bookkeeping: each link's x, y and rotation parts add up to the power the solver integrates, to
// round-off, for a moving fish.
// A link turning about a fixed pivot puts P = -M_o omega into the fluid: with only the tail pitching (head,
// trunk and y still) the tail's power is all rotation, and the solver's work integral equals -omega times its
// moment integral about joint 1, int M_o dt = int M dt - joint1 x int F dt (the pivot does not move). Two
// independent sums of the same traction (forces.cpp), so they agree to float round-off.
TEST(FishEnv, TailPitchingAboutAFixedJointPutsInMinusMomentTimesOmega) {
  FishConfig c = test_config();
  c.set_spin_up_time(0.3);
  fish::FishEnv env(c, 1000);
  env.reset(1);
  double worst = 0, scale = 0;
  for (int n = 0; n < 30; ++n) {
    const float a[4] = {0, 0, 0.03f * std::cos(0.4f * n), 0};
    auto r = env.step(a);
    ASSERT_FALSE(r.terminated) << r.early_stop;
    const auto& li = env.flow().load_integrals();
    const fish::P2 o = fish::joint1(fish::fish_geometry(c), env.state());
    const auto F = li[2].force();
    const double m_o = li[2].moment - (o.x * F.y - o.y * F.x);
    const double omega = a[2] / c.control_dt();
    const auto& p = env.last_power();
    EXPECT_EQ(p.x[2], 0.0);
    EXPECT_EQ(p.y[2], 0.0);
    worst = std::max(worst, std::abs(li[2].power - (-omega * m_o)));
    scale = std::max(scale, std::abs(li[2].power));
  }
  EXPECT_GT(scale, 1e-6);
  EXPECT_LT(worst, 1e-4 * scale) << "worst |W - (-omega int M_o dt)| " << worst << " of " << scale;
}

TEST(FishEnv, PowerPartsSumToTheTotal) {
  FishConfig c = test_config();
  c.set_spin_up_time(0.3);
  fish::FishEnv env(c, 1000);
  env.reset(1);
  double scale = 0;
  for (int n = 0; n < 40; ++n) {
    const float a[4] = {0.01f * std::sin(0.3f * n), -0.02f * std::cos(0.3f * n),
                        0.03f * std::sin(0.3f * n + 1), 0.01f * std::cos(0.2f * n)};
    auto r = env.step(a);
    ASSERT_FALSE(r.terminated) << r.early_stop;
    const auto& p = env.last_power();
    for (int k = 0; k < 3; ++k) {
      const double parts = p.x[k] + p.y[k] + p.rot[k];
      const double mag = std::abs(p.x[k]) + std::abs(p.y[k]) + std::abs(p.rot[k]);
      scale = std::max(scale, mag);
      EXPECT_NEAR(parts, p.total[k], 1e-9 * mag + 1e-15) << "step " << n << " link " << k;
    }
  }
  EXPECT_GT(scale, 1e-4);  // the fish really moved and did work
}

// The observation means the same on every grid: the sensors sit a fixed distance in L* outside the surface
// (the body's own signed distance says so), and a config that would put them inside the BDIM band is refused.
TEST(FishEnv, SensorsSitAFixedDistanceInLStarOutsideTheSurfaceOnEveryGrid) {
  FishConfig c = test_config();
  c.set_spin_up_time(0);
  std::vector<std::vector<cfd::Vec2>> at;
  for (uint32_t res : {16u, 32u, 64u}) {
    c.set_resolution(res);
    fish::FishEnv env(c, 10);
    env.reset(1);
    at.push_back(env.sensor_points());
    const cfd::Body* body = env.flow().body();
    ASSERT_NE(body, nullptr);
    for (auto& p : at.back())
      // The distance from the surface, not from the chord: the offset is along the local chord normal,
      // so the surface distance is the offset to within the profile's slope (a few per cent).
      EXPECT_NEAR(body->sample(p, 0).d, c.sensor_offset(), 0.1 * c.sensor_offset()) << "res " << res;
  }
  for (std::size_t i = 0; i < at[0].size(); ++i)
    for (std::size_t g = 1; g < at.size(); ++g) {
      EXPECT_DOUBLE_EQ(at[g][i].x, at[0][i].x);
      EXPECT_DOUBLE_EQ(at[g][i].y, at[0][i].y);
    }
  c.set_resolution(16);
  c.set_sensor_offset(0.0625);  // one cell at 16 cells per L*: inside the band (eps + 1 = 2 cells)
  try {
    fish::FishEnv env(c, 10);
    FAIL() << "a sensor inside the BDIM band was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("env.fish.sensor_offset"), std::string::npos) << e.what();
  }
  c.set_pressure_sensors(false);  // PTPPO-7 has no sensors to misplace
  EXPECT_NO_THROW(fish::FishEnv(c, 10));
}

// Lily-Pad (the paper's solver) integrates the surface pressure only. A straight fish held still feels a
// friction drag on top of its pressure drag, so the force on the body is more drag than the pressure alone,
// and a body at rest does no work either way; reward_loads PRESSURE makes the headline the pressure's.
TEST(FishEnv, PressureOnlyLoadsLeaveOutTheSkinFrictionDrag) {
  FishConfig c = test_config();
  for (auto loads : {FishConfig::TOTAL, FishConfig::PRESSURE}) {
    c.set_reward_loads(loads);
    fish::FishEnv env(c, 50);
    env.reset(1);
    const float zero[4] = {0, 0, 0, 0};
    for (int i = 0; i < 50; ++i) env.step(zero);
    auto m = env.episode_metrics();
    EXPECT_LT(m["ct_total"], m["ct_pressure"]);
    EXPECT_LT(m["ct_total"], 0);
    EXPECT_NEAR(m["cp_pressure"], 0.0, 1e-6);
    EXPECT_DOUBLE_EQ(m["ct"], loads == FishConfig::PRESSURE ? m["ct_pressure"] : m["ct_total"]);
  }
}

// xi_y = 5 - max(|y|, 5) with y in env.fish.lateral_penalty_unit (default one cell of the 96-cell reward
// grid, 1/96 L*): a heave of 6 steps at 0.03 L puts joint 0 at 0.18 L = 5.76 units, 0.76 past the edge.
TEST(FishEnv, TheLateralPenaltyCountsYInItsUnit) {
  FishConfig c = test_config();
  c.set_spin_up_time(0.2);
  fish::FishEnv env(c, 100);
  env.reset(1);
  const float heave[4] = {0, 0, 0, 0.03f};
  StepResult r;
  for (int i = 0; i < 6; ++i) r = env.step(heave);
  EXPECT_NEAR(r.reward_terms.at("lateral"), -(6 * 0.03 / 3 * 96 - 5), 1e-4);
  c.set_lateral_penalty_unit(1.0 / 3);  // y in link lengths: 0.18 L is far inside the band
  fish::FishEnv in_links(c, 100);
  in_links.reset(1);
  for (int i = 0; i < 6; ++i) r = in_links.step(heave);
  EXPECT_EQ(r.reward_terms.at("lateral"), 0.f);
}

// env.fish.min_substeps: a control step takes at least that many sub-steps; with the default 1 the CFL limit
// alone decides (on the 16-cell grid, 1 or 2 per control step of 0.01 for this small motion).
TEST(FishEnv, MinSubstepsSetsTheSubStepsOfEveryControlStep) {
  const float a[4] = {0.01f, -0.01f, 0.01f, 0.0f};
  auto substeps = [&](unsigned min_substeps) {
    FishConfig c = test_config();
    c.set_spin_up_time(0.2);
    c.set_min_substeps(min_substeps);
    fish::FishEnv env(c, 10);
    env.reset(1);
    std::vector<long> per_step;
    for (int i = 0; i < 4; ++i) {
      const long before = env.flow().steps();
      const StepResult r = env.step(a);
      EXPECT_FALSE(r.terminated) << r.early_stop;
      per_step.push_back(env.flow().steps() - before);
    }
    return per_step;
  };
  for (long n : substeps(1)) EXPECT_LT(n, 6);
  for (long n : substeps(6)) EXPECT_EQ(n, 6);
}

// The reward preference (alpha, beta) weighs two terms of the reward and nothing else: the same actions give
// the same observations bit for bit, and each step's reward under (2, 0.4) is the one under (1, 0.05) with
// its thrust term doubled and its work term times 8. That is what re-scoring a gait search from its capture
// relies on (learner/gait_rescore.h); the tolerance is the float rounding of the recorded terms, times the
// weights' ratio.
TEST(FishEnv, APreferenceChangesOnlyTheThrustAndWorkTerms) {
  FishConfig a = test_config(), b = test_config();
  a.set_spin_up_time(0.2), b.set_spin_up_time(0.2);
  a.set_alpha(1), a.set_beta(0.05);
  b.set_alpha(2), b.set_beta(0.4);
  fish::FishEnv ea(a, 60), eb(b, 60);
  EXPECT_EQ(ea.reset(7), eb.reset(7));
  double ret_a = 0, ret_b = 0, thrust = 0, work = 0;
  for (int n = 0; n < 60; ++n) {
    const float s = float(std::sin(0.6 * n)), c = float(std::cos(0.6 * n));
    const float act[4] = {0.004f * s, 0.015f * c, 0.025f * s, 0.002f * c};
    const StepResult ra = ea.step(act), rb = eb.step(act);
    ASSERT_EQ(ra.obs, rb.obs) << "step " << n;
    ASSERT_FALSE(ra.terminated) << ra.early_stop;
    const double ta = ra.reward_terms.at("thrust"), wa = ra.reward_terms.at("work");
    const double expected = ra.reward + ta * (2.0 / 1 - 1) + wa * (0.4 / 0.05 - 1);
    EXPECT_NEAR(rb.reward, expected, 1e-6 * (std::abs(ta) + 8 * std::abs(wa)) + 1e-12) << "step " << n;
    for (const char* k : {"posture", "accel", "lateral", "early"})
      EXPECT_EQ(ra.reward_terms.at(k), rb.reward_terms.at(k)) << k << " at step " << n;
    ret_a += ra.reward, ret_b += rb.reward, thrust += ta, work += wa;
  }
  EXPECT_NE(work, 0);  // the motion put work into the fluid: the test weighed something
  std::printf("60 steps: return %.6f at (1, 0.05), %.6f at (2, 0.4); terms' sums thrust %.4f work %.4f\n",
              ret_a, ret_b, thrust, work);
  EXPECT_NEAR(ret_b, ret_a + thrust + 7 * work, 1e-6 * (std::abs(thrust) + 8 * std::abs(work)));
}
