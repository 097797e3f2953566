// Flow: invariants with known answers (free stream, moving-with-the-flow body, hydrostatic force),
// no allocation inside a step, bit-determinism, and error status instead of aborts.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <numbers>
#include <stdexcept>

#include "cfd/flow.h"

using namespace fishrl::cfd;

// Count every allocation of this test binary (replacement new/delete on malloc/free; GCC's
// -Wmismatched-new-delete cannot see that the pair is consistent).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> g_allocs{0};
void* operator new(std::size_t n) {
  ++g_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {
FlowParams small_channel() {
  FlowParams p;
  p.nx = 128, p.ny = 64;
  p.cells_per_length = 16;
  p.nu = 1.0 / 200;
  return p;
}
std::shared_ptr<RigidBody> moving_circle(Vec2 c, double d, Vec2 vel, double heave = 0, double f = 0) {
  auto body = std::make_shared<RigidBody>();
  auto m = std::make_shared<HarmonicMotion>();
  m->pivot0 = c;
  m->velocity = vel;
  m->heave_amp = heave;
  m->frequency = f;
  body->add(std::make_shared<Circle>(0.5 * d), m);
  return body;
}
double max_abs_diff(const Field& a, double value, const Layout& L, int comp_shift = 0) {
  double m = 0;
  for (int j = 0; j < L.ny; ++j)
    for (int i = 0; i < L.nx + comp_shift; ++i) m = std::max(m, std::abs(a[L.cell(i, j)] - value));
  return m;
}
}  // namespace

TEST(Flow, FreeStreamStaysUniform) {
  Flow flow(small_channel());
  ASSERT_EQ(flow.advance_to(1.0), FlowStatus::Ok);
  EXPECT_LT(max_abs_diff(flow.u(), 1.0, flow.layout()), 1e-5);
  EXPECT_LT(max_abs_diff(flow.v(), 0.0, flow.layout()), 1e-5);
}

// advance_to(t_end, max_dt): equal sub-steps, as many as the CFL limit or max_dt asks, whichever is more,
// landing on t_end exactly. The free stream keeps its step limit all along: here the blend's 4 τ = 0.4 grid
// units (0.025), tighter than the CFL number's 0.8 / (1 + 5ν).
TEST(Flow, AMaximumSubStepTakesAtLeastThatManyEqualSubSteps) {
  const long by_cfl = long(std::ceil(0.2 / Flow(small_channel()).cfl_dt() - 1e-9));
  ASSERT_EQ(by_cfl, 8);
  for (const auto& [max_dt, want] : {std::pair{1e300, by_cfl}, {0.1, by_cfl}, {0.02, 10L}, {0.015, 14L}}) {
    Flow flow(small_channel());
    ASSERT_EQ(flow.advance_to(0.2, max_dt), FlowStatus::Ok);
    EXPECT_EQ(flow.steps(), want) << "max_dt " << max_dt;
    EXPECT_EQ(flow.time(), 0.2) << "max_dt " << max_dt;
  }
}

TEST(Flow, BodyMovingWithTheStreamLeavesItUniform) {
  // A circle translating at the free-stream velocity is invisible: u ≡ U (WaterLily's invariant).
  FlowParams p = small_channel();
  Flow flow(p, moving_circle({2.0, 2.0}, 1.0, {1.0, 0.0}));
  ASSERT_EQ(flow.advance_to(1.0), FlowStatus::Ok);
  EXPECT_LT(max_abs_diff(flow.u(), 1.0, flow.layout()), 2e-3);
  EXPECT_LT(max_abs_diff(flow.v(), 0.0, flow.layout()), 2e-3);
}

// The steady Re 40 cylinder (D = 8 cells, 16 x 8 D channel) at two CFL numbers. With a fixed band relaxation
// time (FlowParams::blend_tau) a steady flow is the blend's fixed point (1 − B) g = τ B R whatever dt, so the
// drag agrees to what the time integration leaves (< 0.2 %); with a full relaxation every step (τ = 0) the
// band relaxes at a rate set by dt, the effective wall moves with the CFL number and the drag with it.
double steady_cylinder_drag(double cfl, double blend_tau,
                            BlendIntegrator integrator = BlendIntegrator::Euler) {
  FlowParams p = small_channel();
  p.nu = 0.5 / 40;
  p.cfl = cfl;
  p.blend_tau = blend_tau;
  p.blend_integrator = integrator;
  Flow flow(p, moving_circle({2.0, 2.0}, 0.5, {0.0, 0.0}));
  EXPECT_EQ(flow.advance_to(20.0), FlowStatus::Ok);
  return flow.total_loads({2.0, 2.0}).force().x / (0.5 * 0.5);  // C_D = F / (½ U² D)
}

TEST(Flow, AFixedBlendTimeMakesTheSteadyDragIndependentOfTheTimeStep) {
  const double fixed_coarse = steady_cylinder_drag(0.6, 0.4), fixed_fine = steady_cylinder_drag(0.3, 0.4);
  const double full_coarse = steady_cylinder_drag(0.6, 0.0), full_fine = steady_cylinder_drag(0.3, 0.0);
  std::printf("C_D at cfl 0.6 / 0.3: tau 0.4 %.5f / %.5f, tau 0 %.5f / %.5f\n", fixed_coarse, fixed_fine,
              full_coarse, full_fine);
  // Re 40 at 8 cells per D reads C_D ~ 1.5-1.8 (literature 1.5-1.6 unconfined; 6 % blockage here).
  EXPECT_GT(fixed_coarse, 1.3);
  EXPECT_LT(fixed_coarse, 2.0);
  EXPECT_NEAR(fixed_fine / fixed_coarse, 1.0, 2e-3);
  EXPECT_GT(std::abs(full_fine / full_coarse - 1.0), 1e-2) << "tau = 0: the wall should move with dt";
}

// A step longer than τ relaxes the band in ⌈dt/τ⌉ maps of θ' ≤ 1, with the last projection's pressure inside
// the maps, so the steady drag does not move when dt is several τ. (Without the pressure in the maps: 1.6814
// against 1.7073, since the projection's correction then enters the fixed point with a weight set by the
// number of maps; session 11 capped dt at 1.5 τ instead, over-relaxing by up to 1.5.)
TEST(Flow, ABlendRateStepOfSeveralTausKeepsTheSteadyDrag) {
  const double long_steps = steady_cylinder_drag(0.6, 0.1), short_steps = steady_cylinder_drag(0.15, 0.1);
  std::printf("C_D with tau 0.1 at cfl 0.6 (about 3 maps a step) / 0.15 (one): %.5f / %.5f\n", long_steps,
              short_steps);
  EXPECT_NEAR(long_steps / short_steps, 1.0, 2e-3);
}

// The exponential integrator has Euler's fixed point, (1 − B) s = τ B R, so the steady drag is the same; at
// several maps a step too.
TEST(Flow, BothBlendIntegratorsGiveTheSameSteadyDrag) {
  const auto ex = BlendIntegrator::Exponential;
  const double euler = steady_cylinder_drag(0.6, 0.1), exp_long = steady_cylinder_drag(0.6, 0.1, ex),
               exp_short = steady_cylinder_drag(0.15, 0.1, ex);
  std::printf("C_D with tau 0.1: Euler %.5f, exponential %.5f at cfl 0.6, %.5f at 0.15\n", euler, exp_long,
              exp_short);
  EXPECT_NEAR(exp_long / euler, 1.0, 2e-3);
  EXPECT_NEAR(exp_short / euler, 1.0, 2e-3);
}

// A fixed-dt caller on a whole number of τ: a step one rounding above it must not take one map more (the
// first version compared dt with its 1.5 τ cap exactly and fell back to the full update one rounding above:
// the D = 24 cylinder at τ 0.1, cfl 0.8 read C_D 1.400 against 1.3825 at cfl 0.4).
double steady_cylinder_drag_at_fixed_dt(double dt_over_tau) {
  FlowParams p = small_channel();
  p.nu = 0.5 / 40;
  p.blend_tau = 0.1;
  Flow flow(p, moving_circle({2.0, 2.0}, 0.5, {0.0, 0.0}));
  const double dt = p.blend_tau / p.cells_per_length * dt_over_tau;
  while (flow.time() < 20.0) EXPECT_EQ(flow.step(dt), FlowStatus::Ok);
  return flow.total_loads({2.0, 2.0}).force().x / (0.5 * 0.5);
}

// A moving body too: the heaving circle's mean lateral force with τ = 0.1 at cfl 0.8 (about 3 maps a step)
// and 0.2 (one). The first version, one map over-relaxing up to θ = 1.5, read the 96-cell fish's slow gait 17
// % higher at θ 1.37 than at 0.58.
TEST(Flow, ABlendRateKeepsAMovingBodysForceAtLongSteps) {
  auto mean_fy = [](double cfl) {
    FlowParams p = small_channel();
    p.nu = 1.0 / 1000;
    p.cfl = cfl;
    p.blend_tau = 0.1;
    Flow f(p, moving_circle({2.0, 2.0}, 0.5, {0.0, 0.0}, 0.25, 1.0));
    double fy = 0;
    for (int n = 1; n <= 40; ++n) {
      EXPECT_EQ(f.advance_to(0.05 * n), FlowStatus::Ok);
      fy += std::abs(f.loads(0, {2.0, 2.0}).force().y);
    }
    return fy / 40;
  };
  const double coarse = mean_fy(0.8), fine = mean_fy(0.2);
  std::printf("heaving circle, tau 0.1: mean |F_y| %.5f at cfl 0.8, %.5f at 0.2\n", coarse, fine);
  EXPECT_NEAR(coarse / fine, 1.0, 1e-2);
}

TEST(Flow, ABlendRateStepOnAWholeNumberOfTausUpToRoundingTakesThatManyMaps) {
  EXPECT_EQ(blend_substeps(0.2 * (1 + 1e-12), 0.1), 2);
  EXPECT_EQ(blend_substeps(0.2 * (1 - 1e-12), 0.1), 2);
  EXPECT_EQ(blend_substeps(0.05, 0.1), 1);
  EXPECT_EQ(blend_substeps(5.0, 0.0), 1);
  EXPECT_EQ(blend_substeps(0.4 * (1 + 1e-12), 0.1), kMaxBlendMaps);
  EXPECT_EQ(blend_substeps(0.41, 0.1), 0);  // beyond the maps: the full update
  const double below = steady_cylinder_drag_at_fixed_dt(2 * (1 - 1e-12)),
               above = steady_cylinder_drag_at_fixed_dt(2 * (1 + 1e-12));
  std::printf("C_D at dt = 2 tau (1 -/+ 1e-12): %.6f / %.6f\n", below, above);
  EXPECT_NEAR(above / below, 1.0, 1e-5);
}

// A spinning disc: its shape stays put while its material moves, V = ω ẑ × (x − c). Deep inside it (μ0 = μ1 =
// 0, no pressure force) a blend-rate step is the band's relaxation alone, ds/dt = −s/τ with s = u − V, so the
// slip left of the starting free stream is e^(−t/τ): exactly with the exponential integrator for any step,
// and (1 − θ')^(m n) with Euler's maps, which takes the whole slip in one step of dt = τ and a quarter of it
// less in one of 1.5 τ (two maps) than the exact decay leaves.
struct Spin : Motion {
  Vec2 c;
  double omega;
  Spin(Vec2 c_, double w) : c(c_), omega(w) {}
  Pose pose(double t) const override { return {c, omega * t, {0, 0}, omega}; }
};
double slip_left_deep_in_a_spinning_disc(BlendIntegrator integrator, double dt_over_tau, int steps) {
  FlowParams p = small_channel();
  p.blend_tau = 0.1;
  p.blend_integrator = integrator;
  auto body = std::make_shared<RigidBody>();
  const Vec2 c{2.0, 2.0};
  const double omega = 2.0;
  body->add(std::make_shared<Circle>(1.0), std::make_shared<Spin>(c, omega));
  Flow flow(p, body);
  const double h = 1 / p.cells_per_length, tau = p.blend_tau * h;
  const int i = 32, j = 36;  // the x-face at (2, 2.28): 11.5 cells inside the surface
  const double V = -omega * (p.origin.y + (j + 0.5) * h - c.y);
  const double s0 = flow.u()[flow.layout().cell(i, j)] - V;  // the free stream's slip
  for (int n = 0; n < steps; ++n) EXPECT_EQ(flow.step(dt_over_tau * tau), FlowStatus::Ok);
  return (flow.u()[flow.layout().cell(i, j)] - V) / s0;
}

TEST(Flow, TheExponentialBlendRelaxesASolidsSlipExactlyForAnyStep) {
  const auto ex = BlendIntegrator::Exponential, eu = BlendIntegrator::Euler;
  // float rounding of the decay and of u = V + s: a few 1e-7 of the slip a step
  EXPECT_NEAR(slip_left_deep_in_a_spinning_disc(ex, 0.25, 4), std::exp(-1.0), 2e-6);
  EXPECT_NEAR(slip_left_deep_in_a_spinning_disc(ex, 1.0, 1), std::exp(-1.0), 2e-6);
  EXPECT_NEAR(slip_left_deep_in_a_spinning_disc(ex, 1.5, 1), std::exp(-1.5), 2e-6);
  EXPECT_NEAR(slip_left_deep_in_a_spinning_disc(ex, 3.0, 2), std::exp(-6.0), 2e-6);
  EXPECT_NEAR(slip_left_deep_in_a_spinning_disc(eu, 0.25, 4), std::pow(0.75, 4), 2e-6);
  EXPECT_NEAR(slip_left_deep_in_a_spinning_disc(eu, 1.0, 1), 0.0, 2e-6);
  EXPECT_NEAR(slip_left_deep_in_a_spinning_disc(eu, 1.5, 1), std::pow(0.25, 2), 2e-6);
}

TEST(Flow, RejectsANegativeBlendTime) {
  FlowParams p = small_channel();
  p.blend_tau = -0.1;
  EXPECT_THROW(Flow{p}, std::invalid_argument);
}

TEST(Flow, AdvanceToLandsExactlyWithEqualCflSubsteps) {
  Flow flow(small_channel());
  const double dt_cfl = flow.cfl_dt();
  ASSERT_EQ(flow.advance(0.1), FlowStatus::Ok);
  EXPECT_DOUBLE_EQ(flow.time(), 0.1);
  EXPECT_EQ(flow.steps(), long(std::ceil(0.1 / dt_cfl - 1e-9)));
}

TEST(Flow, HydrostaticPressureForceIsBuoyancy) {
  // p = −y (gravity 1 along −y) ⇒ force on the body = −∮ p n ds = −∫ ∇p dV = (0, π R²): buoyancy.
  FlowParams p = small_channel();
  p.nx = p.ny = 128;
  p.cells_per_length = 32;
  const double R = 0.5;
  const Vec2 c{2.0 + 0.013, 2.0 + 0.021};
  Flow flow(p, moving_circle(c, 2 * R, {0, 1}));  // rising at V = (0, 1)
  flow.set_pressure([](Vec2 x) { return -x.y; });
  const double A = std::numbers::pi * R * R;
  const PartLoads l = flow.loads(0, c - Vec2{1, 0});
  EXPECT_NEAR(l.pressure_force.y / A, 1.0, 0.01);
  EXPECT_NEAR(l.pressure_force.x / A, 0.0, 0.01);
  // Moment about a point 1 to the left of the centre: r × F = (1, 0) × (0, A) = +A (counter-clockwise).
  EXPECT_NEAR(l.moment / A, 1.0, 0.01);
  // Power into the fluid P = −F·V = −A: buoyancy does work on the rising body.
  EXPECT_NEAR(l.power / A, -1.0, 0.01);
}

TEST(Flow, StepDoesNotAllocate) {
  for (int threads :
       {1, 2}) {  // 2: the finest level's loops on two threads (OpenMP's team memory is not new)
    FlowParams p = small_channel();
    p.threads = threads;
    Flow flow(p, moving_circle({2.0, 2.0}, 1.0, {0.0, 0.0}, 0.2, 1.0));
    ASSERT_EQ(flow.advance_to(threads == 1 ? 0.05 : 0.02), FlowStatus::Ok);
    const long before = g_allocs.load();
    for (int i = 0; i < (threads == 1 ? 5 : 2); ++i) ASSERT_EQ(flow.step(0.01), FlowStatus::Ok);
    ASSERT_EQ(flow.advance(threads == 1 ? 0.05 : 0.01), FlowStatus::Ok);
    (void)flow.loads(0, {2, 2});
    (void)flow.pressure_at({3, 2});
    EXPECT_EQ(g_allocs.load() - before, 0) << threads << " threads";
  }
}

TEST(Flow, SameInputsGiveBitIdenticalFields) {
  auto run = [] {
    auto flow =
        std::make_unique<Flow>(small_channel(), moving_circle({2.0, 2.0}, 1.0, {0.0, 0.0}, 0.25, 0.8));
    EXPECT_EQ(flow->advance_to(0.5), FlowStatus::Ok);
    return flow;
  };
  auto a = run(), b = run();
  ASSERT_EQ(a->steps(), b->steps());
  EXPECT_EQ(std::memcmp(a->u().data(), b->u().data(), a->u().size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a->v().data(), b->v().data(), a->v().size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a->p().data(), b->p().data(), a->p().size() * sizeof(float)), 0);
}

TEST(Flow, NonFiniteVelocityReturnsAStatus) {
  Flow flow(small_channel());
  flow.set_velocity([](Vec2 x) {
    return Vec2{
        (x.x > 3 && x.x < 3.1 && x.y > 2 && x.y < 2.1) ? std::numeric_limits<double>::quiet_NaN() : 1.0, 0.0};
  });
  EXPECT_EQ(flow.advance(0.1), FlowStatus::NonFinite);
}

// A body close to a wall or the inlet: the measured band reaches the boundary faces, which the BDIM blend's
// normal-derivative stencil reads. A circle moving onto the bottom wall from 8 cells away to 1 cell, and
// circles at rest 1..4 cells from the wall and the inlet, keep a finite flow (the band once left inf there).
TEST(Flow, BodyNearAWallOrTheInletKeepsAFiniteFlow) {
  const double h = 1.0 / 16, r = 0.25;
  {
    Flow flow(small_channel(), moving_circle({2.0, r + 8 * h}, 2 * r, {0.0, -1.0}));
    EXPECT_EQ(flow.advance_to(7 * h), FlowStatus::Ok);
  }
  for (int k = 1; k <= 4; ++k) {
    Flow wall(small_channel(), moving_circle({2.0, r + k * h}, 2 * r, {0.0, 0.0}));
    EXPECT_EQ(wall.advance_to(0.25), FlowStatus::Ok) << k << " cells from the bottom wall";
    Flow inlet(small_channel(), moving_circle({r + k * h, 2.0}, 2 * r, {0.0, 0.0}));
    EXPECT_EQ(inlet.advance_to(0.25), FlowStatus::Ok) << k << " cells from the inlet";
  }
}

TEST(Flow, VelocityBeyondTheLimitReturnsAStatus) {
  FlowParams p = small_channel();
  p.velocity_limit = 5;
  Flow flow(p);
  flow.set_velocity([](Vec2 x) { return Vec2{1.0, std::abs(x.x - 4) < 0.2 ? 8.0 : 0.0}; });
  EXPECT_EQ(flow.advance(0.1), FlowStatus::VelocityLimit);
}

TEST(Flow, ProjectionLeavesADivergenceFreeField) {
  FlowParams p = small_channel();
  Flow flow(p, moving_circle({2.0, 2.0}, 1.0, {0.0, 0.0}));
  ASSERT_EQ(flow.advance_to(0.5), FlowStatus::Ok);
  // Residual tolerance: rms 1e-4, max 1e-3 per cell (grid units) — check the max bound in fluid.
  EXPECT_LT(flow.last_poisson().r_max, 10 * p.poisson_tol);
  EXPECT_TRUE(flow.last_poisson().converged);
}

TEST(Flow, SamplingInterpolatesLinearFieldsExactly) {
  FlowParams p = small_channel();
  Flow flow(p);
  flow.set_velocity([](Vec2 x) { return Vec2{0.5 + 0.1 * x.x, 0.2 * x.y - 0.05 * x.x}; });
  flow.set_pressure([](Vec2 x) { return 2 * x.x - x.y; });
  const Vec2 q{3.217, 1.733};
  EXPECT_NEAR(flow.pressure_at(q), 2 * q.x - q.y, 1e-5);
  const Vec2 v = flow.velocity_at(q);
  EXPECT_NEAR(v.x, 0.5 + 0.1 * q.x, 1e-5);
  EXPECT_NEAR(v.y, 0.2 * q.y - 0.05 * q.x, 1e-5);
  EXPECT_NEAR(flow.vorticity_cell(40, 30), -0.05, 1e-4);  // ω = ∂v/∂x − ∂u/∂y
}

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cfd/output.h"

TEST(Output, VtiHasTheImageDataArraysAndTheirBytes) {
  FlowParams p = small_channel();
  Flow flow(p, moving_circle({2.0, 2.0}, 1.0, {0.0, 0.0}));
  ASSERT_EQ(flow.advance_to(0.1), FlowStatus::Ok);
  const std::string path = (std::filesystem::temp_directory_path() / "fishrl_cfd_test.vti").string();
  ASSERT_TRUE(write_vti(flow, path));
  std::ifstream in(path, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key : {"ImageData", "WholeExtent=\"0 128 0 64 0 1\"", "Name=\"velocity\"",
                          "Name=\"pressure\"", "Name=\"vorticity\"", "Name=\"mu0\"", "</VTKFile>"})
    EXPECT_NE(s.find(key), std::string::npos) << key;
  // Appended block sizes: 4 arrays (3 + 1 + 1 + 1 floats per cell), each with an 8-byte header.
  const std::size_t cells = 128 * 64;
  const std::size_t start = s.find("encoding=\"raw\">\n_") + 17;
  const std::size_t end = s.rfind("\n  </AppendedData>");
  EXPECT_EQ(end - start, 4 * 8 + 6 * cells * sizeof(float));
  std::filesystem::remove(path);
}

TEST(Output, PngIsAValidImageOfTheRightSize) {
  FlowParams p = small_channel();
  Flow flow(p, moving_circle({2.0, 2.0}, 1.0, {0.0, 0.0}));
  ASSERT_EQ(flow.advance_to(0.1), FlowStatus::Ok);
  const std::string path = (std::filesystem::temp_directory_path() / "fishrl_cfd_test.png").string();
  PngOptions o;
  o.pixels_per_cell = 2;
  ASSERT_TRUE(write_png(flow, path, o));
  std::ifstream in(path, std::ios::binary);
  unsigned char hdr[24];
  in.read(reinterpret_cast<char*>(hdr), 24);
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(std::memcmp(hdr, sig, 8), 0);
  const unsigned height = (hdr[20] << 24) | (hdr[21] << 16) | (hdr[22] << 8) | hdr[23];
  EXPECT_EQ(height, 2u * 64u);
  EXPECT_FALSE(write_png(flow, "/nonexistent-dir/x.png", o));
  std::filesystem::remove(path);
}

TEST(Flow, RejectsGridsWithoutMultigridLevels) {
  FlowParams p = small_channel();
  p.nx = 127;  // odd: no coarse level
  EXPECT_THROW(Flow f(p), std::invalid_argument);
}

TEST(Flow, LoadIntegralsAreTheSumOfTheSubStepsEndLoads) {
  // Against an independent sum of loads() sampled after every step of an identical flow.
  FlowParams p = small_channel();
  p.integrate_loads = true;
  FlowParams q = p;
  q.integrate_loads = false;
  Flow a(p, moving_circle({2.0, 2.0}, 1.0, {0.0, 0.0}, 0.2, 1.0));
  Flow b(q, moving_circle({2.0, 2.0}, 1.0, {0.0, 0.0}, 0.2, 1.0));
  double ix = 0, w = 0;
  for (int n = 0; n < 10; ++n) {
    const double dt = 0.01;
    ASSERT_EQ(a.step(dt), FlowStatus::Ok);
    ASSERT_EQ(b.step(dt), FlowStatus::Ok);
    const PartLoads l = b.loads(0, {0, 0});
    ix += dt * l.force().x;
    w += dt * l.power;
  }
  EXPECT_NEAR(a.load_integrals()[0].force().x, ix, 1e-12 + 1e-9 * std::abs(ix));
  EXPECT_NEAR(a.load_integrals()[0].power, w, 1e-12 + 1e-9 * std::abs(w));
  EXPECT_NE(ix, 0.0);
  a.reset_load_integrals();
  EXPECT_EQ(a.load_integrals()[0].power, 0.0);
}

TEST(Flow, PartLoadsOfAStraightThreeLinkFoilAddUpToTheWholeFoil) {
  // A NACA0012 cut into three capped sections is the same body as the whole foil, so the per-part
  // loads must add up to the whole foil's (at 2° incidence, t = 0.3 after an impulsive start).
  FlowParams p;
  p.nx = 256, p.ny = 128;
  p.cells_per_length = 64;
  p.nu = 1.0 / 1000;
  auto fixed = [](Vec2 x0, double angle) {
    auto m = std::make_shared<HarmonicMotion>();
    m->pivot0 = x0;
    m->angle0 = angle;
    return m;
  };
  const double a = -2.0 * std::numbers::pi / 180;
  auto whole = std::make_shared<RigidBody>();
  whole->add(std::make_shared<NacaFoil>(1.0, 0.12, 0.0), fixed({1.0, 1.0}, a));
  auto links = std::make_shared<RigidBody>();
  for (int i = 0; i < 3; ++i)
    links->add(std::make_shared<NacaFoil>(1.0, 0.12, i / 3.0, 0.0, 0.4, i / 3.0, (i + 1) / 3.0),
               fixed(Vec2{1.0, 1.0} + rotate(Vec2{i / 3.0, 0.0}, a), a));
  Flow fw(p, whole), fl(p, links);
  ASSERT_EQ(fw.advance_to(0.3), FlowStatus::Ok);
  ASSERT_EQ(fl.advance_to(0.3), FlowStatus::Ok);
  const PartLoads w = fw.loads(0, {1.0, 1.0});
  const PartLoads sum = fl.total_loads({1.0, 1.0});
  EXPECT_NEAR(sum.force().x, w.force().x, 0.05 * std::abs(w.force().x));
  EXPECT_NEAR(sum.force().y, w.force().y, 0.05 * std::abs(w.force().y));
  EXPECT_NEAR(sum.moment, w.moment, 0.05 * std::abs(w.moment));
  EXPECT_GT(w.force().y, 0);  // rotated by −2°: trailing edge down, nose-up incidence, lift +y
}

namespace {
// Largest mirror defect about the centre line y = W/2 of the velocity (u even, v odd) and the pressure.
double mirror_defect(const Flow& f) {
  const Layout& L = f.layout();
  double m = 0;
  for (int j = 0; j < L.ny; ++j)
    for (int i = 0; i < L.nx; ++i) {
      const int k = L.cell(i, j), km = L.cell(i, L.ny - 1 - j);
      m = std::max(
          {m, double(std::abs(f.u()[k] - f.u()[km])), double(std::abs(f.v()[k] + f.v()[km + L.sx]))});
    }
  return m;
}
}  // namespace

// A symmetric body on the centre line of a symmetric channel keeps a mirror-symmetric flow, to float
// round-off: a NACA0012 at zero incidence, 16 cells per chord (≤ 1 cell half-thick, so its chord line lies
// inside the BDIM band), Re 6000, t = 1. One float ulp of U is 1.2e-7 and the round-off (FMA contraction
// rounds mirror terms differently) grows to ≈ 1e-6 by t = 2 in the fish's channel; 1e-5 is the bound.
// What it catches: a chord line that takes the upper side's normal (0.05 U), a plain red-black
// chequerboard smoother (1.6e-4 U).
TEST(Flow, SymmetricFoilOnTheCentreLineKeepsAMirrorSymmetricFlow) {
  FlowParams p;
  p.nx = 96, p.ny = 48;
  p.cells_per_length = 16;
  p.nu = 1.0 / 6000;
  auto body = std::make_shared<RigidBody>();
  auto m = std::make_shared<HarmonicMotion>();
  m->pivot0 = {1.0, 1.5};
  body->add(std::make_shared<NacaFoil>(1.0, 0.12, 0.0), m);
  Flow f(p, body);
  ASSERT_EQ(f.advance_to(1.0), FlowStatus::Ok);
  std::printf("mirror defect at t = 1: %.3g U\n", mirror_defect(f));
  EXPECT_LT(mirror_defect(f), 1e-5);
  EXPECT_LT(std::abs(f.loads(0, {1.0, 1.5}).force().y), 1e-4);  // no lift (C_L < 2e-4)
}

// One multigrid solve commutes with the mirror: a symmetric source and symmetric coefficients (a body on
// the centre line) give a symmetric pressure after one V-cycle, to float round-off (measured 8e-11 of
// max |x|), although the residual is still 0.11 of the source. A plain
// red-black chequerboard on an even number of rows maps red onto black under the mirror: its defect here
// was 1.9e-5.
TEST(Multigrid, OneCycleCommutesWithTheMirror) {
  const int nx = 128, ny = 64;
  Layout L(nx, ny, 2);
  Field Lx(L.size(), 0.f), Ly(L.size(), 0.f), x(L.size(), 0.f), b(L.size(), 0.f);
  auto mu = [&](double X, double Y) {  // μ0 = kern0 of a disc's distance, centred on the centre line
    const double d = std::hypot(X - 40, Y - 32) - 6;
    return float(d <= -1  ? 0.0
                 : d >= 1 ? 1.0
                          : 0.5 * (1 + d + std::sin(std::numbers::pi * d) / std::numbers::pi));
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) Lx[L.cell(i, j)] = mu(i, j + 0.5);
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) Ly[L.cell(i, j)] = mu(i + 0.5, j);
  unsigned s = 12345;
  for (int j = 0; j < ny / 2; ++j)
    for (int i = 0; i < nx; ++i) {
      s = s * 1103515245u + 12345u;
      b[L.cell(i, j)] = b[L.cell(i, ny - 1 - j)] = float(int(s >> 16) % 2001 - 1000) / 1000.f;
    }
  // Also with band sweeps over a box about the disc: set_focus is given a box one row off symmetric (rows
  // 23-40 against 24-39 mirrored) and makes it symmetric.
  // And one iteration of the Krylov solve (its scalars are sums over mirrored fields: the same either way).
  for (const int sweeps : {0, 8, -8}) {
    std::fill(x.begin(), x.end(), 0.f);
    Field bs = b;
    MultiLevelPoisson mg(L, false, false, Lx.data(), Ly.data(), x.data(), bs.data());
    mg.band_sweeps = std::abs(sweeps);
    mg.krylov = sweeps < 0;
    mg.set_focus(30, 51, 23, 40);
    const auto r = mg.solve(0, 1, 1.0, 1);
    double xmax = 0, defect = 0;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        xmax = std::max(xmax, double(std::abs(x[L.cell(i, j)])));
        defect = std::max(defect, double(std::abs(x[L.cell(i, j)] - x[L.cell(i, ny - 1 - j)])));
      }
    std::printf("one %s, %d band sweeps: residual %.3g of the source, mirror defect %.3g of max |x|\n",
                sweeps < 0 ? "Krylov iteration" : "V-cycle", std::abs(sweeps), r.r_rms / r.r0_rms,
                defect / xmax);
    EXPECT_GT(r.r_rms / r.r0_rms, 1e-3);  // far from converged
    // Yet symmetric to round-off: 1e-7 is under 2 float ulps (measured 6.5e-11 both ways); the sweeps over
    // the box as given, one row off symmetric, leave 9.8e-7.
    EXPECT_LT(defect, 1e-7 * xmax);
  }
}

namespace {
// An ellipse of BDIM coefficients (μ0 = kern0 of an approximate distance, semi-axes ax x ay cells about
// (40, 30)) and a random source on the fluid cells (zero where a face is covered: a body's divergence), for
// the solver's own tests. A slender one (25 x 1.5) is a foil's tail: its interior and the thin band are
// what the coarse levels cannot represent.
template <class T>
struct EllipseProblem {
  using Arr = std::vector<T, AlignedAllocator<T>>;
  Layout L{128, 64, 2};
  Arr Lx, Ly, x, b;
  EllipseProblem(double ax, double ay, unsigned seed)
      : Lx(L.size(), T(0)), Ly(L.size(), T(0)), x(L.size(), T(0)), b(L.size(), T(0)) {
    auto mu = [&](double X, double Y) {
      const double d = (std::hypot((X - 40) / ax, (Y - 30) / ay) - 1) * std::min(ax, ay);
      return T(d <= -1  ? 0.0
               : d >= 1 ? 1.0
                        : 0.5 * (1 + d + std::sin(std::numbers::pi * d) / std::numbers::pi));
    };
    for (int j = 0; j < L.ny; ++j)
      for (int i = 1; i < L.nx; ++i) Lx[L.cell(i, j)] = mu(i, j + 0.5);
    for (int j = 1; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i) Ly[L.cell(i, j)] = mu(i + 0.5, j);
    source(seed);
  }
  /// A fluid cell: all four faces open (the domain's own walls count as open).
  bool fluid(int i, int j) const {
    const int k = L.cell(i, j);
    return (i == 0 || Lx[k] == T(1)) && (i + 1 == L.nx || Lx[k + 1] == T(1)) && (j == 0 || Ly[k] == T(1)) &&
           (j + 1 == L.ny || Ly[k + L.sx] == T(1));
  }
  void source(unsigned s) {
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i) {
        s = s * 1103515245u + 12345u;
        b[L.cell(i, j)] = fluid(i, j) ? T(int(s >> 16) % 2001 - 1000) / T(1000) : T(0);
      }
  }
  /// The mean of x over fluid cells, and max |x − mean| there.
  std::pair<double, double> spread_and_mean() const {
    double m = 0;
    int n = 0;
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i)
        if (fluid(i, j)) m += x[L.cell(i, j)], ++n;
    m /= n;
    double s = 0;
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i)
        if (fluid(i, j)) s = std::max(s, std::abs(double(x[L.cell(i, j)]) - m));
    return {s, m};
  }
};
}  // namespace

// The Krylov solve (flexible CG, one V-cycle and the band sweeps as its preconditioner) converges to the
// V-cycles' solution, in fewer cycles: a slender body leaves a few slow modes that the V-cycle alone reduces
// slowly and the conjugate directions remove. Double precision, to 1e-10.
TEST(Multigrid, KrylovReachesTheVCyclesSolutionInFewerCycles) {
  EllipseProblem<double> plain(25, 1.5, 7), kry(25, 1.5, 7);
  MultiLevelPoissonT<double> a(plain.L, false, false, plain.Lx.data(), plain.Ly.data(), plain.x.data(),
                               plain.b.data());
  MultiLevelPoissonT<double> k(kry.L, false, false, kry.Lx.data(), kry.Ly.data(), kry.x.data(), kry.b.data());
  for (auto* mg : {&a, &k}) mg->band_sweeps = 8, mg->set_focus(12, 69, 25, 36);
  k.krylov = true;
  const auto ra = a.solve(1e-10, 300, 1.0, 1), rk = k.solve(1e-10, 300, 1.0, 1);
  const auto [sa, ma] = plain.spread_and_mean();
  const auto [sk, mk] = kry.spread_and_mean();
  double diff = 0;
  for (int j = 0; j < plain.L.ny; ++j)
    for (int i = 0; i < plain.L.nx; ++i)
      if (plain.fluid(i, j))
        diff = std::max(diff, std::abs((plain.x[plain.L.cell(i, j)] - ma) - (kry.x[kry.L.cell(i, j)] - mk)));
  std::printf("to 1e-10: V-cycles %d cycles, Krylov %d; solutions differ by %.2g of their spread\n",
              ra.cycles, rk.cycles, diff / sa);
  ASSERT_TRUE(ra.converged);
  ASSERT_TRUE(rk.converged);
  EXPECT_LT(2 * rk.cycles, ra.cycles);
  EXPECT_LT(diff, 1e-8 * sa);  // both at a residual of 1e-10 on an O(1) source
}

// A constant is in A's null space, so a Krylov direction with a mean would move x's level without changing
// the residual, iteration after iteration, until float no longer resolved the pressure's gradient (found as a
// fish's C_T of 0.10 instead of 0.14 at a tolerance under float's floor). Many warm-started solves that
// stall at the floor keep the level within the solution's own spread.
TEST(Multigrid, KrylovKeepsThePressureLevelAtTheFloatFloor) {
  EllipseProblem<float> p(25, 1.5, 3);
  MultiLevelPoisson mg(p.L, false, false, p.Lx.data(), p.Ly.data(), p.x.data(), p.b.data());
  mg.band_sweeps = 8;
  mg.set_focus(12, 69, 25, 36);
  mg.krylov = true;
  int cycles = 0;
  for (unsigned n = 0; n < 20; ++n) {
    p.source(3 + n % 2);  // two sources in turn: every solve starts away from its answer
    cycles += mg.solve(1e-12, 32, 1.0, 1).cycles;
  }
  const auto [spread, mean] = p.spread_and_mean();
  std::printf("20 solves stalled at float's floor (%d cycles): level %.3g, spread %.3g\n", cycles, mean,
              spread);
  EXPECT_EQ(cycles, 20 * 32);
  EXPECT_LT(std::abs(mean), 0.1 * spread);
}

// A moving body's solve leaves its slowest error in the band, where the coarse levels' averaged coefficients
// miss it; sweeps over the band's box after each V-cycle remove it for a fraction of a cycle's cost. The
// answer is the same to the solver's tolerance: the heaving circle's lateral force agrees to 1 % (the
// tolerance's own effect on forces, docs/cfd.md: ~1 % of C_T from 1e-4 to 1e-6).
TEST(Flow, BandSweepsCutTheVCyclesOfAMovingBodyAndKeepItsForce) {
  auto run = [](int sweeps) {
    FlowParams p = small_channel();
    p.nu = 1.0 / 1000;
    p.poisson_band_sweeps = sweeps;
    p.poisson_krylov = false;  // the plain V-cycles at session 12's tolerance, which the sweeps were made for
    p.poisson_tol = 1e-4;
    Flow f(p, moving_circle({2.0, 2.0}, 0.5, {0.0, 0.0}, 0.25, 1.0));
    double fy = 0;
    long cycles = 0;
    for (int n = 1; n <= 20; ++n) {
      EXPECT_EQ(f.advance_to(0.05 * n), FlowStatus::Ok);
      fy += std::abs(f.loads(0, {2.0, 2.0}).force().y);
    }
    cycles = f.timers().vcycles;
    return std::make_pair(fy / 20, cycles);
  };
  const auto [fy0, c0] = run(0);
  const auto [fy8, c8] = run(8);
  std::printf("heaving circle: mean |F_y| %.5f / %.5f, V-cycles %ld / %ld without / with 8 band sweeps\n",
              fy0, fy8, c0, c8);
  EXPECT_LT(double(c8), 0.9 * double(c0));
  EXPECT_NEAR(fy8 / fy0, 1.0, 1e-2);
}

TEST(Flow, RejectsNegativeBandSweeps) {
  FlowParams p = small_channel();
  p.poisson_band_sweeps = -1;
  EXPECT_THROW(Flow{p}, std::invalid_argument);
}

// A moving body changes μ0 only near itself, so Flow::step updates the coarse coefficients in that box alone:
// it must give what the whole update gives, to the bit, also where the box wraps a periodic side.
TEST(Multigrid, BoxUpdateEqualsTheFullUpdate) {
  for (const bool periodic : {false, true}) {
    const int nx = 96, ny = 48;
    Layout L(nx, ny, 2);
    auto disc = [&](Field& Lx, Field& Ly, double cx, double cy) {
      auto mu = [&](double X, double Y) {
        const double d = std::hypot(X - cx, Y - cy) - 5;
        return float(d <= -1 ? 0.0 : d >= 1 ? 1.0 : 0.5 * (1 + d));
      };
      for (int j = 0; j < ny; ++j)
        for (int i = periodic ? 0 : 1; i < nx; ++i) Lx[L.cell(i, j)] = mu(i, j + 0.5);
      for (int j = 1; j < ny; ++j)
        for (int i = 0; i < nx; ++i) Ly[L.cell(i, j)] = mu(i + 0.5, j);
    };
    Field Lx0(L.size(), 0.f), Ly0(L.size(), 0.f), b0(L.size(), 0.f);
    disc(Lx0, Ly0, 30, 20);
    unsigned s = 777;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        s = s * 1103515245u + 12345u;
        b0[L.cell(i, j)] = float(int(s >> 16) % 2001 - 1000) / 1000.f;
      }
    // Two solvers on equal copies; the disc moves to the domain's left edge (the box then wraps when
    // periodic).
    Field Lx1 = Lx0, Ly1 = Ly0, Lx2 = Lx0, Ly2 = Ly0, b1 = b0, b2 = b0, x1(L.size(), 0.f), x2(L.size(), 0.f);
    MultiLevelPoisson full(L, periodic, false, Lx1.data(), Ly1.data(), x1.data(), b1.data());
    MultiLevelPoisson boxed(L, periodic, false, Lx2.data(), Ly2.data(), x2.data(), b2.data());
    for (Field* f : {&Lx1, &Lx2}) std::fill(f->begin(), f->end(), 0.f);
    for (Field* f : {&Ly1, &Ly2}) std::fill(f->begin(), f->end(), 0.f);
    disc(Lx1, Ly1, 3, 22);
    disc(Lx2, Ly2, 3, 22);
    // Faces changed: the old disc's box and the new one's (radius 5 + the kernel's 1, rounded out).
    full.update();
    boxed.update(0, 37, 13, 29);
    if (periodic) boxed.update(nx - 4, nx, 13, 29);
    const auto r1 = full.solve(0, 3, 1.0, 3), r2 = boxed.solve(0, 3, 1.0, 3);
    EXPECT_EQ(r1.r_rms, r2.r_rms) << "periodic " << periodic;
    int differ = 0;
    for (std::size_t k = 0; k < x1.size(); ++k) differ += std::memcmp(&x1[k], &x2[k], sizeof(float)) != 0;
    EXPECT_EQ(differ, 0) << "periodic " << periodic;
    // And a box that misses the change does not give the full update's answer (the test can fail).
    Field Lx3 = Lx0, Ly3 = Ly0, b3 = b0, x3(L.size(), 0.f);
    MultiLevelPoisson stale(L, periodic, false, Lx3.data(), Ly3.data(), x3.data(), b3.data());
    std::copy(Lx1.begin(), Lx1.end(), Lx3.begin());
    std::copy(Ly1.begin(), Ly1.end(), Ly3.begin());
    stale.update(60, 70, 0, 5);
    const auto r3 = stale.solve(0, 3, 1.0, 3);
    EXPECT_NE(r3.r_rms, r1.r_rms);
  }
}
