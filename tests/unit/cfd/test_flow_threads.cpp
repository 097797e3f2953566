// FlowParams::threads: a flow stepped on 1, 2 and 3 threads is the same flow to the last bit (velocity,
// pressure, loads, load integrals, V-cycles), with every row loop forced onto the threads
// (parallel_min_cells = 0, down to the coarsest smoothed multigrid level), in a channel with a moving
// three-part NACA foil and in a periodic box with a heaving circle. The guard: a one-ulp change of one
// face's initial velocity does show in the compared bits, so an order-dependent sum could not hide.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "cfd/flow.h"
#include "cfd/parallel.h"

using namespace fishrl::cfd;

namespace {

// Steps per run: a thread-dependent result shows at the first step, and a step with every loop on the
// threads has a few hundred barriers (slow on a loaded machine: each waits for a descheduled thread).
constexpr int kSteps = 6;

// The bench's moving body, scaled down: three NACA0012 sections, each heaving and pitching with its own
// phase, on a 160 x 80 channel at 40 cells per chord (levels 160x80 ... 10x5), Re 6000.
FlowParams channel() {
  FlowParams p;
  p.nx = 160, p.ny = 80;
  p.cells_per_length = 40;
  p.nu = 1.0 / 6000;
  p.integrate_loads = true;
  return p;
}
std::shared_ptr<RigidBody> three_part_foil() { return make_three_section_foil({1.0, 1.0}, 2.0); }
// Periodic in x and y (the smoother's ghost rows and columns), a circle heaving across the box's middle.
FlowParams periodic_box() {
  FlowParams p;
  p.nx = p.ny = 64;
  p.cells_per_length = 32;
  p.nu = 1.0 / 1000;
  p.bx = BoundaryX::Periodic;
  p.by = BoundaryY::Periodic;
  p.integrate_loads = true;
  return p;
}
std::shared_ptr<RigidBody> heaving_circle() {
  auto body = std::make_shared<RigidBody>();
  auto m = std::make_shared<HarmonicMotion>();
  m->pivot0 = {1.0, 1.0};
  m->frequency = 1.5;
  m->heave_amp = 0.2;
  body->add(std::make_shared<Circle>(0.25), m);
  return body;
}

struct Outcome {
  std::vector<float> u, v, p;
  std::vector<PartLoads> integrals;
  PartLoads loads;
  long steps = 0, vcycles = 0;
  double r_rms = 0;
};

// `steps` CFL steps of a fresh flow (its own body) on `threads` threads; nudge = one face's initial u
// one ulp up (the guard).
template <class MakeBody>
Outcome run(FlowParams p, MakeBody make_body, int threads, int steps, bool nudge = false) {
  p.threads = threads;
  p.parallel_min_cells = 0;
  Flow flow(p, make_body());
  if (nudge) {
    const Vec2 face{(p.nx / 2) * flow.h(), (p.ny / 3 + 0.5) * flow.h()};  // a lower x-face, in the fluid
    flow.set_velocity([&](Vec2 x) {
      const bool here = std::abs(x.x - face.x) < 1e-9 && std::abs(x.y - face.y) < 1e-9;
      return Vec2{here ? double(std::nextafter(1.f, 2.f)) : 1.0, 0.0};
    });
  }
  Outcome o;
  for (int n = 0; n < steps; ++n) EXPECT_EQ(flow.step(flow.cfl_dt()), FlowStatus::Ok) << "step " << n;
  o.u.assign(flow.u().begin(), flow.u().end());
  o.v.assign(flow.v().begin(), flow.v().end());
  o.p.assign(flow.p().begin(), flow.p().end());
  o.integrals = flow.load_integrals();
  o.loads = flow.total_loads({1.0, 1.0});
  o.steps = flow.steps();
  o.vcycles = flow.timers().vcycles;
  o.r_rms = flow.last_poisson().r_rms;
  return o;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}
bool same_bits(const PartLoads& a, const PartLoads& b) {
  const double x[] = {a.pressure_force.x, a.pressure_force.y, a.viscous_force.x,
                      a.viscous_force.y,  a.moment,           a.power,
                      a.pressure_power};
  const double y[] = {b.pressure_force.x, b.pressure_force.y, b.viscous_force.x,
                      b.viscous_force.y,  b.moment,           b.power,
                      b.pressure_power};
  return std::memcmp(x, y, sizeof x) == 0;
}

void expect_identical(const Outcome& a, const Outcome& b, const char* what) {
  EXPECT_EQ(a.steps, b.steps) << what;
  EXPECT_EQ(a.vcycles, b.vcycles) << what;
  EXPECT_TRUE(same_bits(a.u, b.u)) << what << ": u";
  EXPECT_TRUE(same_bits(a.v, b.v)) << what << ": v";
  EXPECT_TRUE(same_bits(a.p, b.p)) << what << ": p";
  EXPECT_TRUE(same_bits(a.loads, b.loads)) << what << ": loads";
  ASSERT_EQ(a.integrals.size(), b.integrals.size()) << what;
  for (std::size_t k = 0; k < a.integrals.size(); ++k)
    EXPECT_TRUE(same_bits(a.integrals[k], b.integrals[k])) << what << ": load integrals of part " << k;
  EXPECT_EQ(std::memcmp(&a.r_rms, &b.r_rms, sizeof(double)), 0) << what << ": residual";
}

}  // namespace

TEST(FlowThreads, MovingFoilIsBitIdenticalOnOneTwoAndThreeThreads) {
  const Outcome one = run(channel(), three_part_foil, 1, kSteps);
  // Not a trivial flow: the foil moved, pushed the fluid and took several V-cycles per step.
  EXPECT_GT(std::abs(one.loads.force().y), 1e-3);
  EXPECT_GE(one.vcycles, 2 * one.steps);
  expect_identical(one, run(channel(), three_part_foil, 2, kSteps), "2 threads");
  expect_identical(one, run(channel(), three_part_foil, 3, kSteps), "3 threads");
}

// The default blend rate (FlowParams::blend_tau = 0.1) relaxes the band by θ = dt/τ ≠ 1 (an extra pass over
// the band's box before the blend), which the tests above run; the full relaxation (τ = 0, the scheme before
// session 12) skips that pass. Both are row-local.
TEST(FlowThreads, MovingFoilWithTheFullRelaxationIsBitIdenticalOnOneAndTwoThreads) {
  FlowParams p = channel();
  p.blend_tau = 0;
  const Outcome one = run(p, three_part_foil, 1, kSteps);
  expect_identical(one, run(p, three_part_foil, 2, kSteps), "2 threads");
}

// The exponential blend integrator's maps are row-local too (an exp a band face).
TEST(FlowThreads, MovingFoilWithTheExponentialBlendIsBitIdenticalOnOneAndTwoThreads) {
  FlowParams p = channel();
  p.blend_integrator = BlendIntegrator::Exponential;
  const Outcome one = run(p, three_part_foil, 1, kSteps);
  EXPECT_GT(std::abs(one.loads.force().y), 1e-3);
  expect_identical(one, run(p, three_part_foil, 2, kSteps), "2 threads");
}

TEST(FlowThreads, PeriodicBoxIsBitIdenticalOnOneTwoAndThreeThreads) {
  const Outcome one = run(periodic_box(), heaving_circle, 1, kSteps);
  EXPECT_GT(std::abs(one.loads.force().y), 1e-3);
  expect_identical(one, run(periodic_box(), heaving_circle, 2, kSteps), "2 threads");
  expect_identical(one, run(periodic_box(), heaving_circle, 3, kSteps), "3 threads");
}

TEST(FlowThreads, TheComparisonSeesAOneUlpDifference) {
  const Outcome a = run(channel(), three_part_foil, 1, kSteps);
  const Outcome b = run(channel(), three_part_foil, 1, kSteps, true);
  EXPECT_FALSE(same_bits(a.u, b.u) && same_bits(a.p, b.p));
}

TEST(FlowThreads, TheDefaultThresholdKeepsSmallGridsOnOneThreadWithTheSameBits) {
  // parallel_min_cells at its default: the 160 x 80 grid's finest levels run on 2 threads, the coarse
  // ones on one; still the same bits as one thread everywhere.
  FlowParams p = channel();
  p.threads = 2;
  Flow two(p, three_part_foil());
  p.threads = 1;
  Flow one(p, three_part_foil());
  for (int n = 0; n < kSteps; ++n) {
    ASSERT_EQ(one.step(one.cfl_dt()), FlowStatus::Ok);
    ASSERT_EQ(two.step(two.cfl_dt()), FlowStatus::Ok);
  }
  EXPECT_EQ(std::memcmp(one.p().data(), two.p().data(), one.p().size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(one.u().data(), two.u().data(), one.u().size() * sizeof(float)), 0);
}

TEST(FlowThreads, MultigridSolveIsBitIdenticalOnOneAndThreeThreads) {
  const int nx = 128, ny = 64;
  Layout L(nx, ny, 2);
  // Plain V-cycles and the Krylov solve (whose dot products are per-row sums added in row order).
  for (const bool krylov : {false, true}) {
    auto solve = [&](int threads) {
      Field Lx(L.size(), 0.f), Ly(L.size(), 0.f), x(L.size(), 0.f), b(L.size(), 0.f);
      for (int j = 0; j < ny; ++j)
        for (int i = 1; i < nx; ++i) Lx[L.cell(i, j)] = std::hypot(i - 40.0, j + 0.5 - 30.0) < 8 ? 0.f : 1.f;
      for (int j = 1; j < ny; ++j)
        for (int i = 0; i < nx; ++i) Ly[L.cell(i, j)] = std::hypot(i + 0.5 - 40.0, j - 30.0) < 8 ? 0.f : 1.f;
      unsigned s = 12345;
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          s = s * 1103515245u + 12345u;
          b[L.cell(i, j)] = float(int(s >> 16) % 2001 - 1000) / 1000.f;
        }
      MultiLevelPoisson mg(L, true, false, Lx.data(), Ly.data(), x.data(), b.data(), {threads, 0});
      mg.band_sweeps =
          3;  // the band box's sweeps too: rows about the centre pair (31, 32), split over threads
      mg.set_focus(28, 53, 18, 43);
      mg.krylov = krylov;
      const PoissonResult r = mg.solve(0, 4, 1.0, 4);
      EXPECT_EQ(r.cycles, 4);
      return std::make_pair(std::vector<float>(x.begin(), x.end()), r.r_rms);
    };
    const auto one = solve(1), three = solve(3);
    EXPECT_TRUE(same_bits(one.first, three.first)) << (krylov ? "krylov" : "V-cycles");
    EXPECT_EQ(one.second, three.second);
  }
}

TEST(FlowThreads, BadThreadCountsAreRefused) {
  for (int n : {0, -1, 257}) {
    FlowParams p = channel();
    p.threads = n;
    EXPECT_THROW(Flow f(p), std::invalid_argument) << n;
  }
}

TEST(FlowThreads, OneThreadNeverEntersOpenMpAndTwoCountTheirRegionsAndBarriers) {
  // parallel.h's promise (a one-thread solver runs every loop on the calling thread, outside OpenMP) and the
  // counts fishrl-bench threads prices with this machine's fork, join and barrier costs.
  FlowParams p = channel();
  p.parallel_min_cells = 0;
  p.threads = 1;
  Flow one(p, three_part_foil());
  const ParallelCounts before = parallel_counts();
  ASSERT_EQ(one.step(one.cfl_dt()), FlowStatus::Ok);
  const ParallelCounts after_one = parallel_counts();
  EXPECT_EQ(after_one.regions, before.regions);
  EXPECT_EQ(after_one.barriers, before.barriers);

  p.threads = 2;
  Flow two(p, three_part_foil());
  const ParallelCounts built = parallel_counts();
  ASSERT_EQ(two.step(two.cfl_dt()), FlowStatus::Ok);
  const ParallelCounts after_two = parallel_counts();
  // Every stencil pass of a step is a region: far more than ten; the smoother's colour passes add barriers.
  EXPECT_GT(after_two.regions - built.regions, 10);
  EXPECT_GT(after_two.barriers - built.barriers, after_two.regions - built.regions);
}

TEST(FlowThreads, EachRowLoopOnATeamIsOneRegionAndASmallOneNone) {
  const ThreadPolicy two{2, 100};
  auto counts = [] { return parallel_counts(); };
  std::vector<int> rows(64, 0);
  ParallelCounts c0 = counts();
  for_rows(two, 0, 64, 64 * 1000, [&](int ja, int jb, int) {
    for (int j = ja; j < jb; ++j) rows[j] += 1;
  });
  ParallelCounts c1 = counts();
  EXPECT_EQ(c1.regions - c0.regions, 1);
  EXPECT_EQ(c1.barriers - c0.barriers, 0);
  for_each_row(two, 0, 64, 64 * 1000, [&](int j, int) { rows[j] += 1; });
  ParallelCounts c2 = counts();
  EXPECT_EQ(c2.regions - c1.regions, 1);
  EXPECT_EQ(c2.barriers - c1.barriers, 1);             // the dynamic loop's own
  for_rows(two, 0, 64, 99, [&](int ja, int jb, int) {  // below min_cells: the calling thread
    for (int j = ja; j < jb; ++j) rows[j] += 1;
  });
  EXPECT_EQ(counts().regions, c2.regions);
  for (int j = 0; j < 64; ++j) EXPECT_EQ(rows[j], 3) << "row " << j;
}
