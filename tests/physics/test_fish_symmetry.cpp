// Mirror symmetry of the fish in its channel. The domain, the inflow and the free-slip walls are symmetric
// about the centre line y = W/2, and so are the discrete operators (worker/cfd: QUICK with the median
// limiter, the BDIM blend with mirror normals on the foil's chord line, the mirror-coloured red-black
// smoother). So a gait and its mirror (every amplitude negated) must give the same thrust and power and
// the opposite lateral force, and the straight fish no lateral force at all.
//
// Tolerances. In exact arithmetic both statements hold exactly; what breaks them is float32 round-off
// (≈ 6e-8 relative per operation; FMA contraction rounds a·b + c·d differently from c·d + a·b) and its
// growth by the wake's instability. Measured with the straight fish at 16 and 32 cells per L*: the largest
// mirror defect of the velocity is ≈ 1.4e-6 U at t = 2 and grows by ≈ e^(0.75 t), reaching 1e-3 U only at
// t ≈ 10-14 (the onset of shedding from round-off). The runs here end at t ≤ 2.4, where the defects of the
// coefficients are ≲ 1e-5 of their size. We allow 1e-3 of the run's largest coefficient: a hundredfold
// margin for other compilers and flags, yet 25 (gait) to 700 (straight fish) times below the defects the
// solver had while the foil's chord line took the upper side's normal (straight fish C_L = 0.035 at 16
// cells), so an asymmetric stencil of first order in h fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "fish/fish_env.h"

using namespace fishrl;

namespace {

constexpr double kTol = 1e-3;

FishConfig symmetry_config(int resolution) {
  FishConfig c;
  c.set_resolution(resolution);
  c.set_reynolds(6000);
  c.set_control_dt(0.01);
  c.set_spin_up_time(1.0);
  return c;
}

// The coefficients over every step, from the per-step impulses (C = 2 x mean force, c = 1, L = L*), and
// the per-step lateral force.
struct Coefficients {
  double ct = 0, cl = 0, cp = 0;
  std::vector<double> lateral;
};

// a_i = sign A_i cos(omega t_n + p_i), t_n = n control_dt: the paper's trig gait, mirrored for sign = -1.
Coefficients swim(int resolution, int steps, std::array<double, 4> amp, double omega,
                  std::array<double, 4> phase, double sign) {
  // Each run computes its own spin-up: a developed flow cached on disk by another build must not stand in
  // for this solver's ("" disables the disk cache).
  setenv("FISHRL_CACHE_DIR", "", 1);
  const FishConfig c = symmetry_config(resolution);
  fish::FishEnv env(c, uint32_t(steps));
  env.reset(1);
  Coefficients out;
  double fx = 0, fy = 0, p = 0;
  for (int n = 0; n < steps; ++n) {
    const double t = n * c.control_dt();
    float a[4];
    for (int i = 0; i < 4; ++i) a[i] = float(sign * amp[i] * std::cos(omega * t + phase[i]));
    const StepResult r = env.step(a);
    EXPECT_FALSE(r.terminated) << r.early_stop;
    if (r.terminated) break;
    fx += r.info.at("thrust"), fy += r.info.at("lateral"), p += r.info.at("power");
    out.lateral.push_back(r.info.at("lateral"));
  }
  out.ct = 2 * fx / steps, out.cl = 2 * fy / steps, out.cp = 2 * p / steps;
  return out;
}

}  // namespace

// Trunk and tail flapping at f = 1.5, the tail (0.03 rad per step: 0.32 rad amplitude) a quarter period
// ahead; two periods after the straight spin-up, on the 24-cell grid (h = 1/24 is not a binary fraction,
// so mirror faces are mirror images only to round-off, as on most grids).
TEST(FishSymmetry, MirroredGaitGivesTheSameThrustAndPowerAndTheOppositeLift) {
  const std::array<double, 4> amp{0, 0.01, 0.03, 0}, phase{0, 0, 1.5708, 0};
  const double omega = 2 * std::numbers::pi * 1.5;
  const int steps = 134;  // two periods of 1/1.5 at control_dt 0.01
  const Coefficients a = swim(24, steps, amp, omega, phase, +1), b = swim(24, steps, amp, omega, phase, -1);
  std::printf("gait:   C_T %.6f C_P %.6f C_L %+.6f\nmirror: C_T %.6f C_P %.6f C_L %+.6f\n", a.ct, a.cp, a.cl,
              b.ct, b.cp, b.cl);
  ASSERT_EQ(a.lateral.size(), b.lateral.size());
  // The scales: the run's largest coefficient (here C_L) and the largest lateral force of a step.
  const double scale = std::max({std::abs(a.cp), std::abs(a.ct), std::abs(a.cl)});
  double fy_max = 0, fy_defect = 0;
  for (std::size_t n = 0; n < a.lateral.size(); ++n) {
    fy_max = std::max(fy_max, std::abs(a.lateral[n]));
    fy_defect = std::max(fy_defect, std::abs(a.lateral[n] + b.lateral[n]));
  }
  std::printf("scale %.4f; per step: max |F_y| %.4f, max |F_y + F_y,mirror| %.3g\n", scale, fy_max,
              fy_defect);
  EXPECT_GT(fy_max, 0.05);  // the gait does push sideways: the lateral check is not vacuous
  EXPECT_NEAR(b.ct, a.ct, kTol * scale);
  EXPECT_NEAR(b.cp, a.cp, kTol * scale);
  EXPECT_NEAR(b.cl, -a.cl, kTol * scale);
  EXPECT_LT(fy_defect, kTol * fy_max);  // step by step, not only on average
}

// The straight fish held still: C_L = 0 by symmetry, at both a binary (16) and a non-binary (24) cell size.
TEST(FishSymmetry, StraightFishHasNoLateralForce) {
  for (int res : {16, 24}) {
    const Coefficients r = swim(res, 100, {0, 0, 0, 0}, 0, {0, 0, 0, 0}, +1);
    std::printf("straight fish, %d cells/L*: C_T %.5f C_L %+.3g\n", res, r.ct, r.cl);
    EXPECT_LT(r.ct, 0);  // drag
    EXPECT_LT(std::abs(r.cl), kTol * std::abs(r.ct)) << res << " cells per length";
  }
}
