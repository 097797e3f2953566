// Physics validations against known answers (tolerances and sources: docs/cfd.md, Validation).
// Each prints its figures as JSON; resolutions are chosen so the label runs in CI's budget.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "cases.h"

using namespace fishrl::validate;
using fishrl::cfd::LoadTime;

TEST(Physics, TaylorGreenConvergesAtSecondOrder) {
  TaylorGreenOptions o;  // Re 1000, 32/64/128 cells per box, t = 1
  const TaylorGreenResult r = run_taylor_green(o);
  std::printf("%s\n", r.json.str().c_str());
  ASSERT_EQ(r.errors.size(), 3u);
  EXPECT_GE(r.min_order, 1.8);
  EXPECT_LT(r.errors.back(), 1e-3);
}

TEST(Physics, MultigridReducesTheResidualMillionfoldInTenCycles) {
  PoissonOptions o;  // 256 x 256, plain and with an immersed circle
  const PoissonResult r = run_poisson(o);
  std::printf("%s\n", r.json.str().c_str());
  EXPECT_LE(r.cycles_plain, 10);
  EXPECT_LE(r.reduction_plain, 1e-6);
  EXPECT_LE(r.cycles_body, 10);
  EXPECT_LE(r.reduction_body, 1e-6);
}

TEST(Physics, CylinderRe100SheddingMatchesTheLiterature) {
  CylinderOptions o;
  o.resolution = 24;  // 24 cells per D, domain 32 D x 24 D (768 x 576, 4 % blockage), cylinder 8 D
  o.domain_x = 32;    // from the inlet; t = 80 D/U, statistics over [40, 80] (≈ 6.7 periods)
  o.domain_y = 24;
  o.t_end = 80;
  o.t_stats = 40;
  const CylinderResult r = run_cylinder(o);
  std::printf("%s\n", r.json.str().c_str());
  ASSERT_EQ(r.status, "ok");
  EXPECT_NEAR(r.cd_mean, 1.33, 0.05 * 1.33);
  // The surface integral measures the drag of the flow that the momentum balance over a box around the body
  // measures (control_volume.h): with the wall-shear stress they agree to 1 % from D = 24 on in the 16 D-high
  // domain (docs/cfd.md, Near-body accuracy); the band-edge strain read 5 % low here.
  EXPECT_NEAR(r.cd_mean, r.cd_cv, 0.02 * r.cd_cv);
  EXPECT_NEAR(r.st, 0.165, 0.04 * 0.165);
  EXPECT_NEAR(r.cl_amp, 0.33, 0.15 * 0.33);
}

TEST(Physics, AcceleratingCircleHasUnitAddedMass) {
  AddedMassOptions o;  // D = 64 cells in a 16 D box (confinement adds ≈ 0.8 %), a = 1, t in [0.02, 0.1]
  const AddedMassResult r = run_added_mass(o);
  std::printf("%s\n", r.json.str().c_str());
  EXPECT_NEAR(r.ca, 1.0, 0.05);
}

TEST(Physics, HeavingCylinderPowerIsReadWhereThePressureActs) {
  // A circle heaving y = A sin ωt at KC 0.63 in fluid at rest (heaving_cylinder.cpp). The step's pressure
  // is its impulse over dt, i.e. it acts at the middle of the step. Read with the body of the step's end,
  // the added-mass force F = −C_a m ÿ meets a velocity dt/2 late, which adds C_a m ⟨ÿ²⟩ dt/2 to the mean
  // power: C_a ω dt/2 in units of ½ m A² ω³ (0.13 at 25 steps per period, three times the power the flow
  // dissipates). Read at the middle, the mean power converges in dt.
  HeaveOptions o;  // D = 32 cells, 16 D box, A = 0.1 D, f = 0.5, 3 periods, fitted over the last 2
  auto run = [&](int steps, LoadTime lt) {
    HeaveOptions q = o;
    q.steps_per_period = steps, q.load_time = lt;
    const HeaveResult r = run_heaving_cylinder(q);
    std::printf("%s\n", r.json.str().c_str());
    EXPECT_EQ(r.status, "ok");
    return r;
  };
  const HeaveResult end25 = run(25, LoadTime::End), mid25 = run(25, LoadTime::MidStep);
  const HeaveResult mid100 = run(100, LoadTime::MidStep);
  const double omega = 2 * std::numbers::pi * o.frequency, dt = 1.0 / o.frequency / 25;
  const double bias = mid25.ca * omega * dt / 2;
  EXPECT_NEAR(end25.power - mid25.power, bias, 0.1 * bias);
  // The mid-step power at 25 steps per period within 25 % of that at 100 (the end-step one is 2.3x it).
  EXPECT_NEAR(mid25.power, mid100.power, 0.25 * mid100.power);
  EXPECT_GT(mid100.power, 0);  // the Stokes layer dissipates
  EXPECT_NEAR(mid25.ca, 1.0, 0.1);
}

TEST(Physics, PitchingFoilConvergesWithThrustAndFroudeEfficiencyBelowOne) {
  // Paper appendix A: NACA0016 pitching about the LE, Sr = 0.3, A_D = 2 (St_A = 0.6), Re 6000, at
  // 16, 32, 64, 96 cells per chord (4 cycles, averages over the last 2; 128 is in the tool).
  // Known answers: well above the drag-to-thrust transition (Lagopoulos et al. 2019) C_T > 0, the foil
  // works on the fluid (C_P > 0), 0 < η < 1, and the grid-to-grid change shrinks.
  std::vector<double> ct;
  std::printf("cells/chord   C_T      C_P      eta\n");
  for (int res : {16, 32, 64, 96}) {
    FoilOptions o;
    o.resolution = res;
    o.cycles = 4, o.avg_cycles = 2;
    const FoilResult r = run_pitching_foil(o);
    std::printf("%s\n", r.json.str().c_str());
    std::printf("%6d   %8.4f %8.4f %8.4f\n", res, r.ct, r.cp, r.eta);
    ASSERT_EQ(r.status, "ok");
    EXPECT_GT(r.ct, 0);
    EXPECT_GT(r.cp, 0);
    EXPECT_GT(r.eta, 0);
    EXPECT_LT(r.eta, 1);
    ct.push_back(r.ct);
  }
  EXPECT_LT(std::abs(ct[3] - ct[2]), std::abs(ct[1] - ct[0]));
  EXPECT_LT(std::abs(ct[3] - ct[2]), 0.1 * ct[3]);
}

TEST(Physics, PitchingFoilHasDragAtSmallAmplitudeAndThrustAtLarge) {
  // The drag-to-thrust transition lies between: a nearly still foil has drag (C_T < 0), at
  // A_D = 2 it has thrust. Cheap version of the zero-thrust table (16 cells per chord).
  FoilOptions o;
  o.resolution = 16;
  o.cycles = 4, o.avg_cycles = 2;
  o.ad = 0.1;
  const FoilResult lo = run_pitching_foil(o);
  o.ad = 2.0;
  const FoilResult hi = run_pitching_foil(o);
  std::printf("%s\n%s\n", lo.json.str().c_str(), hi.json.str().c_str());
  EXPECT_LT(lo.ct, 0);
  EXPECT_GT(hi.ct, 0);
}
