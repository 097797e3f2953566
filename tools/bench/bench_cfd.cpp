// fishrl-bench cfd [--steps N] [--samples S] [--case NAME] [--threads T]: ns per cell per time step of the
// BDIM solver (one thread unless --threads), split into body measurement / momentum (convection–diffusion +
// BDIM blend) / projection / rest, for Taylor–Green 256², the Re 100 cylinder and a moving three-part foil
// on 576 x 288, with V-cycles and the mean step dt U/h. Thread CPU time on one thread, wall time on more
// (fishrl-bench threads compares the two).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <time.h>

#include "bench.h"
#include "cfd/flow.h"

namespace {
using namespace fishrl::cfd;

// Thread CPU time in ns (the machine is shared: wall time would include other processes); wall time when
// the solver runs on several threads (this thread's CPU time would miss the others' work).
double clock_ns(bool wall) {
  timespec ts;
  clock_gettime(wall ? CLOCK_MONOTONIC : CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e9 + double(ts.tv_nsec);
}

struct Case {
  std::string name;
  FlowParams params;
  std::shared_ptr<const Body> body;
  std::function<Vec2(Vec2)> init;
  int warmup;
};

std::vector<Case> make_cases() {
  std::vector<Case> cases;
  {  // Taylor–Green 256², periodic, Re 1000 on the box.
    FlowParams p;
    p.nx = p.ny = 256;
    p.cells_per_length = 256;
    p.nu = 1e-3;
    p.bx = BoundaryX::Periodic;
    p.by = BoundaryY::Periodic;
    const double k = 2 * std::numbers::pi;
    cases.push_back(
        {"taylor-green 256x256", p, nullptr,
         [k](Vec2 x) {
           return Vec2{std::sin(k * x.x) * std::cos(k * x.y), -std::cos(k * x.x) * std::sin(k * x.y)};
         },
         20});
  }
  {  // Cylinder Re 100, D = 32 cells, 16 D x 8 D, static body.
    FlowParams p;
    p.nx = 512, p.ny = 256;
    p.cells_per_length = 32;
    p.nu = 0.01;
    p.remeasure = false;
    cases.push_back({"cylinder Re100 512x256", p, make_fixed_circle({4, 4}, 1.0),
                     [](Vec2 x) {
                       return Vec2{1.0, 0.2 * std::exp(-(x.x - 5) * (x.x - 5) - (x.y - 4) * (x.y - 4))};
                     },
                     300});
  }
  {  // Moving body on the fish grid: three NACA0012 sections (a fish at 96 cells per length),
     // each heaving and pitching with its own phase, Re 6000.
    FlowParams p;
    p.nx = 576, p.ny = 288;
    p.cells_per_length = 96;
    p.nu = 1.0 / 6000;
    auto body = make_three_section_foil({1.5, 1.5}, 1.0);
    cases.push_back({"moving 3-part foil 576x288", p, body, [](Vec2) { return Vec2{1.0, 0.0}; }, 100});
    // Baselines in the same run: plain V-cycles at the same tolerance, session 12's solve (plain V-cycles
    // at 1e-4, whose leftover biased the thrust), and that without the band sweeps after each V-cycle.
    p.poisson_krylov = false;
    cases.push_back({"moving, V-cycles, same tol", p, body, [](Vec2) { return Vec2{1.0, 0.0}; }, 100});
    p.poisson_tol = 1e-4;
    cases.push_back({"moving, V-cycles, tol 1e-4", p, body, [](Vec2) { return Vec2{1.0, 0.0}; }, 100});
    p.poisson_band_sweeps = 0;
    cases.push_back({"moving, 1e-4, no band sweeps", p, body, [](Vec2) { return Vec2{1.0, 0.0}; }, 100});
  }
  return cases;
}
}  // namespace

FISHRL_BENCH(cfd,
             "[--steps N] [--samples S] [--case NAME] [--threads T]: BDIM solver: ns per cell-step "
             "(measure/momentum/projection/rest), V-cycles, bytes per cell") {
  int steps = 40, samples = 5, threads = 1;
  std::string only;
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--steps") steps = std::stoi(args[i + 1]);
    if (args[i] == "--samples") samples = std::stoi(args[i + 1]);
    if (args[i] == "--case") only = args[i + 1];
    if (args[i] == "--threads") threads = std::stoi(args[i + 1]);
  }
  if (threads < 1 || threads > kMaxThreads) {
    std::fprintf(stderr, "fishrl-bench cfd: --threads must be 1..%d (got %d)\n", kMaxThreads, threads);
    return 2;
  }
  const bool wall = threads > 1;
  if (threads == 1)
    std::printf(
        "fishrl-bench cfd: one thread, %d samples of %d steps after warm-up; thread CPU ns per cell per "
        "step\n",
        samples, steps);
  else
    std::printf(
        "fishrl-bench cfd: %d threads, %d samples of %d steps after warm-up; wall ns per cell per step\n",
        threads, samples, steps);
  // dt U/h: the mean step in grid units. A scheme that shortens the CFL step looks cheaper per cell-step than
  // it is per unit of simulated time (docs/cfd.md, "One projection a step"), so compare both.
  std::printf("%-28s %9s %8s %8s %8s | %7s %7s %7s %7s | %7s %7s %7s\n", "case", "cells", "min", "median",
              "max", "measure", "moment.", "project", "rest", "Vcyc/st", "dt U/h", "B/cell");
  int failed = 0;
  for (Case& c : make_cases()) {
    if (!only.empty() && c.name.find(only) == std::string::npos) continue;
    c.params.threads = threads;
    Flow flow(c.params, c.body);
    flow.set_velocity(c.init);
    // A flow that stopped (non-finite, velocity limit) would be timed on garbage: its row is marked, exit 1.
    FlowStatus status = FlowStatus::Ok;
    for (int i = 0; i < c.warmup && status == FlowStatus::Ok; ++i) status = flow.step(flow.cfl_dt());
    const double cells = double(c.params.nx) * c.params.ny;
    std::vector<double> per;
    StepTimers before = flow.timers();
    const double t_before = flow.time();
    for (int s = 0; s < samples; ++s) {
      const double t0 = clock_ns(wall);
      for (int i = 0; i < steps; ++i) {
        const FlowStatus st = flow.step(flow.cfl_dt());
        if (status == FlowStatus::Ok) status = st;
      }
      per.push_back((clock_ns(wall) - t0) / (cells * steps));
    }
    const StepTimers& t = flow.timers();
    const double n = double(t.steps - before.steps) * cells;
    std::vector<double> sorted = per;
    std::sort(sorted.begin(), sorted.end());
    const double dt_grid = (flow.time() - t_before) / flow.h() / double(t.steps - before.steps);
    std::printf("%-28s %9.0f %8.1f %8.1f %8.1f | %7.1f %7.1f %7.1f %7.1f | %7.2f %7.3f %7.0f\n",
                c.name.c_str(), cells, sorted.front(), sorted[sorted.size() / 2], sorted.back(),
                (t.measure_ns - before.measure_ns) / n, (t.momentum_ns - before.momentum_ns) / n,
                (t.projection_ns - before.projection_ns) / n, (t.rest_ns - before.rest_ns) / n,
                double(t.vcycles - before.vcycles) / double(t.steps - before.steps), dt_grid,
                double(flow.bytes()) / cells);
    if (status != FlowStatus::Ok) {
      std::printf("  ^ %s: the flow stopped (%s); its figures are not a measurement\n", c.name.c_str(),
                  to_string(status));
      ++failed;
    }
  }
  std::printf(
      "target: <= 20 ns/cell-step for the moving body on one core (WaterLily.jl serial CPU: 150-270, 3D)\n");
  return failed > 0 ? 1 : 0;
}
