// fishrl-bench fish [resolutions=16,48,96] [steps=100] [convergence=32,48,64,96] [periods=3] [cfl=C]
// [blend_tau=T] [band_sweeps=B] [tol=X] [krylov=0|1] [min_substeps=M] [blend_integrator=0|1] (the last seven
// override env.fish's defaults for every run; blend_integrator 1 = EXPONENTIAL): (1) wall time per control
// step and per 200-step episode of the fish at each resolution, split into CFD (the solver's own step
// timers), sensors and forces (the rest of FishEnv::step) and policy inference (the paper's transformer, K =
// 20, through the worker's PolicyRuntime); (2) C_T and eta of one thrust gait over whole periods at each
// resolution: the fish's grid convergence.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "acting_policy.h"
#include "bench.h"
#include "fish/fish_env.h"
#include "fish/spin_up_cache.h"
#include "policy_runtime.h"
#include "thrust_gait.h"

namespace {
using fishrl::bench::arg;
using fishrl::bench::thrust_gait;
using namespace fishrl;

double cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::vector<int> ints(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');) v.push_back(std::stoi(t));
  return v;
}

// The fish every run of the bench swims: env.fish's defaults with the bench's overrides (cfl=, blend_tau=,
// band_sweeps=, tol=, krylov=, min_substeps=, blend_integrator=); an argument not given keeps the default.
FishConfig base_fish(const std::vector<std::string>& args) {
  FishConfig c;
  c.set_spin_up_time(1.0);
  auto given = [&](const char* key) { return !arg(args, key, "").empty(); };
  auto num = [&](const char* key) { return std::stod(arg(args, key, "")); };
  if (given("cfl")) c.set_cfl(num("cfl"));
  if (given("blend_tau")) c.set_blend_tau(num("blend_tau"));
  if (given("band_sweeps")) c.set_poisson_band_sweeps(unsigned(num("band_sweeps")));
  if (given("tol")) c.set_poisson_tol(num("tol"));
  if (given("krylov")) c.set_poisson_krylov(num("krylov") != 0);
  if (given("min_substeps")) c.set_min_substeps(unsigned(num("min_substeps")));
  if (given("blend_integrator"))
    c.set_blend_integrator(num("blend_integrator") == 1 ? FishConfig::EXPONENTIAL : FishConfig::EULER);
  return c;
}

FishConfig fish_at(FishConfig c, int res) {
  c.set_resolution(res);
  return c;
}

}  // namespace

FISHRL_BENCH(fish,
             "fish control step split (CFD / sensors+forces / policy) per resolution; C_T, eta convergence") {
  const auto res = ints(arg(args, "resolutions", "16,48,96"));
  const int steps = std::stoi(arg(args, "steps", "100"));
  const auto conv = ints(arg(args, "convergence", "32,48,64,96"));
  const int periods = std::stoi(arg(args, "periods", "3"));
  const FishConfig base = base_fish(args);
  fish::set_spin_up_cache_dir("");  // time the spin-up honestly, every time

  PolicyConfig pc;
  pc.set_arch(PolicyConfig::TRANSFORMER);
  pc.set_history(20);
  const std::vector<float> low(4, -0.03f), high(4, 0.03f);
  auto rt = policy::PolicyRuntime::from_blob(pc, 20, 4, low, high,
                                             policy::initial_weights_blob(pc, 20, 4, low, high, 1));
  std::printf(
      "fishrl-bench fish: one thread, %d control steps (dt 0.01) of a 1.5 Hz thrust gait after a spin-up "
      "to t = 1; CPU seconds of this thread; cfl %g (at least %u sub-steps a control step), blend_tau %g "
      "h/U "
      "(%s maps), band sweeps %u, pressure solve %s to %g\n",
      steps, base.cfl(), base.min_substeps(), base.blend_tau(),
      base.blend_integrator() == FishConfig::EXPONENTIAL ? "exponential" : "Euler",
      base.poisson_band_sweeps(), base.poisson_krylov() ? "Krylov (V-cycle preconditioner)" : "V-cycles",
      base.poisson_tol());
  std::printf("%-6s %-10s %8s %10s %10s %10s %10s %10s %12s | %s\n", "cells", "grid", "spinup s", "step ms",
              "CFD ms", "sens+frc ms", "policy ms", "substeps", "200-step ep s",
              "CFD ns/cell-substep: measure momentum projection rest, V-cycles/substep");
  int failed = 0;
  for (int r : res) {
    fish::FishEnv env(fish_at(base, r), uint32_t(steps));
    double t0 = cpu_s();
    auto obs = env.reset(1);
    const double spin = cpu_s() - t0;
    auto gait = make_trig_gait(thrust_gait(), 4, low, high);
    const auto& tm0 = env.flow().timers();
    const cfd::StepTimers t0m = tm0;
    const double cfd0 = tm0.measure_ns + tm0.momentum_ns + tm0.projection_ns + tm0.rest_ns;
    const long sub0 = tm0.steps;
    double step_s = 0, pol_s = 0;
    rt->reset_episode(1);
    int taken = 0;  // an episode that ended early (divergence, link limit) is timed over the steps it ran
    for (int n = 0; n < steps; ++n) {
      t0 = cpu_s();
      auto p = rt->act(obs, false);  // timed only: the gait drives the fish so every grid swims the same
      pol_s += cpu_s() - t0;
      auto a = gait->act(obs, uint32_t(n), n * 0.01);
      t0 = cpu_s();
      auto s = env.step(a.action);
      step_s += cpu_s() - t0;
      obs = s.obs;
      ++taken;
      if (s.terminated) break;
    }
    const auto& tm = env.flow().timers();
    const double cfd_s = 1e-9 * (tm.measure_ns + tm.momentum_ns + tm.projection_ns + tm.rest_ns - cfd0);
    const double per = 1e3 / std::max(taken, 1);
    const int nx = env.flow().params().nx, ny = env.flow().params().ny;
    char grid[32];
    std::snprintf(grid, sizeof grid, "%dx%d", nx, ny);
    const double cs = double(tm.steps - sub0) * nx * ny;  // cell-substeps
    std::printf("%-6d %-10s %8.2f %10.3f %10.3f %10.3f %10.3f %10.2f %12.2f | %.1f %.1f %.1f %.1f, %.2f\n", r,
                grid, spin, step_s * per, cfd_s * per, (step_s - cfd_s) * per, pol_s * per,
                double(tm.steps - sub0) / steps, 200 * (step_s + pol_s) / steps,
                (tm.measure_ns - t0m.measure_ns) / cs, (tm.momentum_ns - t0m.momentum_ns) / cs,
                (tm.projection_ns - t0m.projection_ns) / cs, (tm.rest_ns - t0m.rest_ns) / cs,
                double(tm.vcycles - t0m.vcycles) / double(tm.steps - sub0));
    if (taken < steps) {
      std::printf("  ^ the episode ended after %d of %d steps; the row is that part's cost\n", taken, steps);
      ++failed;
    }
  }
  std::printf(
      "\nC_T and eta of the same gait over the last whole periods (%d periods after 1 transient) per "
      "resolution\n",
      periods);
  std::printf("%-6s %10s %10s %10s %10s %8s %10s\n", "cells", "C_T", "C_P", "eta", "C_L", "St", "wall s");
  for (int r : conv) {
    const auto steps_n = uint32_t(std::lround((periods + 1) / 1.5 / 0.01));
    fish::FishEnv env(fish_at(base, r), steps_n);
    const auto w0 = std::chrono::steady_clock::now();
    auto obs = env.reset(1);
    auto gait = make_trig_gait(thrust_gait(), 4, low, high);
    for (uint32_t n = 0; n < steps_n; ++n) {
      auto s = env.step(gait->act(obs, n, n * 0.01).action);
      obs = s.obs;
      if (s.terminated) {
        std::printf("(the %d-cell episode ended after %u of %u steps)\n", r, n + 1, steps_n);
        ++failed;
      }
      if (s.terminated || s.truncated) break;
    }
    auto m = env.episode_metrics();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    std::printf("%-6d %10.4f %10.4f %10.4f %10.4f %8.3f %10.1f\n", r, m["ct"], m["cp"], m["eta"], m["cl"],
                m["st"], wall);
  }
  return failed > 0 ? 1 : 0;
}
