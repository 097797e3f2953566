// Flow::loads' viscous traction (ViscousStress::WallShear, forces.cpp) against flows with a known wall shear,
// set with set_velocity and no time step, so only the measurement is tested.
//
// Circular Couette flow outside a circle of radius R turning at ω0: u_θ(r) = A r + (ω0 − A) R²/r (no slip at
// r = R; the rigid part A r has no strain). The wall shear τ = ν (∂u_θ/∂r − u_θ/r) at R is 2ν (A − ω0), the
// same all round, so the net force is 0, the moment about the centre M = τ 2πR · R and the power into the
// fluid P = −M ω0. Errors of the measurement: the cubic through the samples at d_k = 1.5, 2.5, 3.5, 4.5 cells
// (ε = 1) misses the δ⁴ term of u_θ(R + δ) = A (2δ − δ²/R + δ³/R² − δ⁴/R³ + …), its p'(0) reading
// −(Σ of the d_k's triple products)/R³ = −93/R³ of 2A, a relative −46.5/R³ with R in cells (third order:
// −1.1 % at R = 16, −0.14 % at 32; the δ⁵ term takes back part of it); the bilinear interpolation errs by
// O(h² ∂²u) at each sample, which the fit divides by h, but ∇²u = 0 here (rigid rotation plus a potential
// vortex), so only its fluctuation with the sample's position in the cell is left, and that averages out
// over the surface; the two-sided delta sums the perimeter exactly in 1D and to O(h²) on a circle. The
// bound: 1.5 times the fit's term plus 1e-3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "cfd/flow.h"

using namespace fishrl::cfd;

namespace {
constexpr double kPi = std::numbers::pi;

struct CouetteLoads {
  PartLoads wall_shear, band_edge;
  double tau_R = 0, circumference = 0, omega0 = 0;
};

// The loads of a circle of radius R (diameter 1, `cells` cells per diameter) turning at ω0 in the Couette
// flow with A = 1, ν = 1/100, centre off the grid's symmetry, measured with both viscous stresses.
CouetteLoads couette_loads(int cells, double omega0) {
  const double R = 0.5, A = 1.0;
  const Vec2 c{2.0 + 0.37 / cells, 2.0 + 0.11 / cells};
  auto body = std::make_shared<RigidBody>();
  auto motion = std::make_shared<ProgrammedMotion>();
  Pose pose;
  pose.origin = c;
  pose.omega = omega0;
  motion->set(0.0, pose);
  body->add(std::make_shared<Circle>(R), motion);
  auto u = [&](Vec2 x) {
    const Vec2 r = x - c;
    const double rr = norm(r);
    if (rr < R) return omega0 * perp(r);                      // the body's own motion inside
    return (A + (omega0 - A) * R * R / (rr * rr)) * perp(r);  // u_θ/r · ẑ × r
  };
  CouetteLoads out;
  for (ViscousStress vs : {ViscousStress::WallShear, ViscousStress::BandEdge}) {
    FlowParams p;
    p.nx = p.ny = 4 * cells;
    p.cells_per_length = cells;
    p.nu = 1.0 / 100;
    p.inflow_u = 0;
    p.bx = BoundaryX::Periodic;
    p.by = BoundaryY::Periodic;
    p.remeasure = false;
    p.viscous_stress = vs;
    Flow flow(p, body);
    flow.set_velocity(u);
    (vs == ViscousStress::WallShear ? out.wall_shear : out.band_edge) = flow.loads(0, c);
  }
  out.tau_R = 2 * (1.0 / 100) * (A - omega0);
  out.circumference = 2 * kPi * R;
  out.omega0 = omega0;
  return out;
}

// Relative error of the moment against M = τ 2πR R.
double moment_error(const CouetteLoads& l, const PartLoads& m) {
  const double M = l.tau_R * l.circumference * 0.5;
  return m.moment / M - 1;
}
// The bound on the relative error at `cells` per diameter (R = cells/2; see the file comment).
double tolerance(int cells) {
  const double R = 0.5 * cells;
  return 1.5 * 46.5 / (R * R * R) + 1e-3;
}
}  // namespace

TEST(Loads, WallShearOfCouetteFlowOnAFixedCircle) {
  double err[3];
  for (int r = 0; r < 3; ++r) {
    const int cells = 32 << r;
    const CouetteLoads l = couette_loads(cells, 0.0);
    const double F = std::abs(l.tau_R) * l.circumference;  // the scale: |τ| times the perimeter
    err[r] = moment_error(l, l.wall_shear);
    EXPECT_NEAR(err[r], 0.0, tolerance(cells)) << cells << " cells per D";
    EXPECT_NEAR(l.wall_shear.viscous_force.x / F, 0.0, tolerance(cells)) << cells;
    EXPECT_NEAR(l.wall_shear.viscous_force.y / F, 0.0, tolerance(cells)) << cells;
    EXPECT_EQ(l.wall_shear.power, 0.0);  // a body at rest does no work
    std::printf("D = %d cells: moment error %.2e (band edge %.2e), |F_v|/(tau 2 pi R) %.1e\n", cells, err[r],
                moment_error(l, l.band_edge),
                std::hypot(l.wall_shear.viscous_force.x, l.wall_shear.viscous_force.y) / F);
  }
  // The fit's error falls away (measured −7.2e-3, −1.0e-4, −6.7e-4 at 32, 64, 128): at least 5x below the
  // 32-cell one at 64 and 128; what is left at 128 is of the size of the delta sum's O(h²) error.
  EXPECT_LT(std::max(std::abs(err[1]), std::abs(err[2])), std::abs(err[0]) / 5);
}

TEST(Loads, WallShearOfCouetteFlowOnATurningCircle) {
  // ω0 = 3: τ = 2ν (1 − 3) = −4ν. The velocity relative to the part's rigid motion at each sample point is
  // what counts: relative to the surface point's velocity the fit would read ν (2A − ω0) = −ν, a quarter.
  for (int cells : {32, 64}) {
    const CouetteLoads l = couette_loads(cells, 3.0);
    EXPECT_NEAR(moment_error(l, l.wall_shear), 0.0, tolerance(cells)) << cells;
    const double M = l.tau_R * l.circumference * 0.5;
    // Power into the fluid −M ω0 (pressure 0): the body drives the fluid, P > 0.
    EXPECT_NEAR(l.wall_shear.power / (-M * l.omega0), 1.0, tolerance(cells)) << cells;
    EXPECT_GT(l.wall_shear.power, 0.0);
  }
}

TEST(Loads, RigidlyMovingFluidExertsNoViscousLoad) {
  // A NACA0012 translating and turning about a point off its chord, in fluid that moves rigidly with it: no
  // strain, so no viscous force, moment or power (float32 storage of u leaves ~1e-7 U per sample). Scale: the
  // Couette stress of the same rotation, ν |ω| times the chord.
  const int cells = 48;
  auto body = std::make_shared<RigidBody>();
  auto motion = std::make_shared<ProgrammedMotion>();
  Pose pose;
  pose.origin = {1.6, 1.45};
  pose.angle = 0.3;
  pose.velocity = {0.4, -0.2};
  pose.omega = 2.5;
  motion->set(0.0, pose);
  body->add(std::make_shared<NacaFoil>(1.0, 0.12, 0.3), motion);
  FlowParams p;
  p.nx = 4 * cells, p.ny = 3 * cells;
  p.cells_per_length = cells;
  p.nu = 1.0 / 100;
  p.inflow_u = 0;
  p.bx = BoundaryX::Periodic;
  p.by = BoundaryY::Periodic;
  Flow flow(p, body);
  flow.set_velocity([&](Vec2 x) { return pose.velocity + pose.omega * perp(x - pose.origin); });
  const PartLoads l = flow.loads(0, pose.origin);
  const double scale = p.nu * pose.omega * 1.0;
  EXPECT_LT(std::hypot(l.viscous_force.x, l.viscous_force.y) / scale, 1e-3);
  EXPECT_LT(std::abs(l.moment) / scale, 1e-3);  // pressure 0, so the moment is the viscous one
  EXPECT_LT(std::abs(l.power) / scale, 1e-3);
}
