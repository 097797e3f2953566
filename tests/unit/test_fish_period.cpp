// The motion's dominant period and the whole-period evaluation window (worker/fish/period.h).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fish/period.h"

using namespace fishrl::fish;

namespace {
// theta_i = sum of the trig gait's actions A cos(omega t + p) (what the fish integrates), y drifting.
std::vector<std::array<double, 4>> gait_motion(double omega, int n, double dt, double drift) {
  std::vector<std::array<double, 4>> x(n);
  std::array<double, 4> q{};
  for (int k = 0; k < n; ++k) {
    q[0] += 0.01 * std::cos(omega * k * dt);
    q[2] += 0.03 * std::cos(omega * k * dt + 1.5708);
    q[3] += drift;
    x[k] = q;
  }
  return x;
}
}  // namespace

TEST(Period, FindsTheGaitFrequencyToAFractionOfTheRecordResolution) {
  const double dt = 0.01;
  for (double f : {0.7, 1.0, 1.37, 2.5, 6.0}) {
    const auto x = gait_motion(2 * std::numbers::pi * f, 400, dt, 1e-4);
    // 400 steps = 4 time units: bins of 0.25; the least-squares tone fit has no leakage bias.
    EXPECT_NEAR(dominant_frequency(x, dt), f, 1e-3 * f) << "f = " << f;
  }
}

TEST(Period, FewPeriodsWithAnOffsetAreStillExact) {
  // 3 periods at f = 1 with the tail's integrated phase offset (theta = A/(w dt) (1 - cos w t)): 300 steps.
  std::vector<std::array<double, 4>> x(300);
  for (int k = 0; k < 300; ++k) x[k] = {0, 0, 0.48 * (1 - std::cos(2 * std::numbers::pi * k * 0.01)), 0};
  EXPECT_NEAR(dominant_frequency(x, 0.01), 1.0, 1e-4);
}

TEST(Period, StillOrDriftingMotionHasNoPeriod) {
  std::vector<std::array<double, 4>> still(300, {0.1, 0.2, 0.3, 0.0});
  EXPECT_EQ(dominant_frequency(still, 0.01), 0.0);
  const auto drift = gait_motion(0.0, 300, 0.01, 1e-3);  // omega 0: a constant action is a straight ramp
  EXPECT_EQ(dominant_frequency(drift, 0.01), 0.0);
  EXPECT_EQ(dominant_frequency({}, 0.01), 0.0);
}

TEST(Period, WindowIsTheLastWholePeriodsAfterTheTransient) {
  // 1000 steps of 0.01 = 10 time units at f = 0.8 (T = 1.25): 8 whole periods, drop 1 -> 7 = 8.75 units.
  Window w = whole_period_window(1000, 0.01, 0.8, 1);
  EXPECT_EQ(w.periods, 7);
  EXPECT_EQ(w.first_step, 1000u - 875u);
  w = whole_period_window(1000, 0.01, 0.8, 0);
  EXPECT_EQ(w.periods, 8);
  EXPECT_EQ(w.first_step, 0u);
  // Shorter than transient + 1 periods: no window (the caller averages the whole episode).
  w = whole_period_window(100, 0.01, 0.8, 1);
  EXPECT_EQ(w.periods, 0);
  EXPECT_EQ(w.first_step, 0u);
  EXPECT_EQ(whole_period_window(100, 0.01, 0.0, 1).periods, 0);
}
