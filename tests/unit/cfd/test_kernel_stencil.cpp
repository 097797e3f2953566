// BDIM kernel moments and the convection stencils against their definitions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cfd/kernel.h"
#include "cfd/stencil.h"

using namespace fishrl::cfd;

TEST(Kernel, ZerothMomentIsTheIntegralOfTheKernel) {
  // kern0(d) = ∫_{-1}^{d} kern: check by midpoint quadrature, and kern0(0) = ½, kern0(±1) = 0, 1.
  const int n = 20000;
  double integral = 0;
  for (int i = 0; i < n; ++i) {
    const double s = -1 + (i + 0.5) * 2.0 / n;
    integral += kern(s) * 2.0 / n;
    if (i % 2000 == 1999) {
      EXPECT_NEAR(kern0(-1 + (i + 1) * 2.0 / n), integral, 1e-7);
    }
  }
  EXPECT_NEAR(integral, 1.0, 1e-7);
  EXPECT_DOUBLE_EQ(kern0(0), 0.5);
  EXPECT_DOUBLE_EQ(kern0(-1), 0);
  EXPECT_DOUBLE_EQ(kern0(1), 1);
}

TEST(Kernel, FirstMomentMatchesItsIntegral) {
  // kern1(d) = −∫_{-1}^{d} s kern(s) ds; peak (1/4 − 1/π²) at 0, zero at ±1.
  const int n = 20000;
  double integral = 0;
  for (int i = 0; i < n; ++i) {
    const double s = -1 + (i + 0.5) * 2.0 / n;
    integral -= s * kern(s) * 2.0 / n;
    if (i % 2000 == 1999) {
      EXPECT_NEAR(kern1(-1 + (i + 1) * 2.0 / n), integral, 1e-7);
    }
  }
  EXPECT_NEAR(kern1(0), 0.25 - 1 / (std::numbers::pi * std::numbers::pi), 1e-12);
  EXPECT_NEAR(kern1(1), 0, 1e-12);
  EXPECT_NEAR(kern1(-1), 0, 1e-12);
  EXPECT_NEAR(mu1(0, 2.0), 2 * (0.25 - 1 / (std::numbers::pi * std::numbers::pi)), 1e-12);
}

TEST(Kernel, Mu0IsThresholdedToZeroDeepInside) {
  EXPECT_EQ(mu0(-0.9995, 1.0), 0.0);
  EXPECT_GT(mu0(-0.99, 1.0), 0.0);
  EXPECT_EQ(mu0(3.0, 1.0), 1.0);
}

TEST(Stencil, QuickIsExactOnQuadratics) {
  // κ = 1/3 upwind interpolation is exact for quadratic data on a uniform grid, where the limiter
  // is inactive (monotone data): q(x) = x², cells at x = 1, 2, 3 (u, c, d), face at x = 2.5.
  auto avg = [](double x) { return x * x + 1.0 / 12; };  // cell average of x² over [x−½, x+½]
  EXPECT_NEAR(quick(float(avg(1)), float(avg(2)), float(avg(3))), 6.25, 1e-5);
  EXPECT_NEAR(quick(0.f, 1.f, 2.f), 1.5f, 1e-6);
}

TEST(Stencil, QuickLimiterKeepsExtremaBounded) {
  // At a local maximum of the data the face value stays within [min(c, d), max(c, d)].
  const float f = quick(0.f, 1.f, 0.f);
  EXPECT_GE(f, 0.f);
  EXPECT_LE(f, 1.f);
  // A jump: no overshoot beyond the downwind value.
  EXPECT_LE(quick(0.f, 0.f, 1.f), 1.f);
  EXPECT_GE(quick(0.f, 0.f, 1.f), 0.f);
  EXPECT_FLOAT_EQ(central(7.f, 1.f, 3.f), 2.f);
}

TEST(Stencil, FluxIsUpwindAndConservative) {
  // Uniform transport of a linear profile with ν = 0: flux = vel · face value (exact).
  float q[8], w[8];
  for (int i = 0; i < 8; ++i) q[i] = float(i), w[i] = 2.f;
  EXPECT_NEAR(flux<Quick>(q, w, 4, 1, 1, 0.f), 2.f * 3.5f, 1e-5);
  for (int i = 0; i < 8; ++i) w[i] = -2.f;
  EXPECT_NEAR(flux<Quick>(q, w, 4, 1, 1, 0.f), -2.f * 3.5f, 1e-5);
  // Pure diffusion: Φ = −ν (q[k] − q[k−1]).
  for (int i = 0; i < 8; ++i) w[i] = 0.f;
  EXPECT_NEAR(flux<Quick>(q, w, 4, 1, 1, 0.5f), -0.5f, 1e-6);
}
