// fishrl-bench threads [--threads N] [--resolution R] [--steps S] [--warmup W] [--repeat K] [--min-cells C]:
// one fish episode on 1 thread and on N threads (FlowParams::threads; C its parallel_min_cells, default
// 8192, to tune) in the same process, from the same developed flow (spin-up to t = 1): S control steps
// (dt 0.01) of the 1.5 Hz thrust gait after W untimed ones, K times each, alternating 1 and N. Prints wall
// ms per control step, wall ns per cell-substep, V-cycles per substep, the CFD split, the speed-up over one
// thread (best of the K runs of each), and whether the N-thread episode ended bit-identical to the
// one-thread episode (velocity, pressure, reward, metrics). Then this machine's probe (machine_probe.h) and
// what the N-thread episode's OpenMP regions and barriers cost at its prices. Wall time: a threaded run's
// CPU time says nothing of its speed, so measure on an otherwise idle machine.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "acting_policy.h"
#include "bench.h"
#include "cfd/openmp_spin.h"
#include "fish/fish_env.h"
#include "machine_probe.h"
#include "thrust_gait.h"

namespace {
using namespace fishrl;

struct Episode {
  double wall_s = 0;         // the timed control steps
  int timed = 0;             // how many (S unless the episode stopped early)
  long substeps = 0;         // CFD sub-steps in them
  cfd::StepTimers timers;    // the flow's split over them
  cfd::ParallelCounts sync;  // OpenMP regions and barriers entered in them
  double ret = 0;            // reward over every step, warm-up included
  std::map<std::string, double> metrics;
  cfd::Flow::Snapshot end;  // the flow after the last step
  const char* spin_up = "";
};

Episode run(int res, const EnvRuntime& runtime, int warmup, int steps) {
  FishConfig c;
  c.set_resolution(uint32_t(res));
  c.set_spin_up_time(1.0);
  fish::FishEnv env(c, uint32_t(warmup + steps), runtime);
  Episode e;
  auto obs = env.reset(1);
  e.spin_up = env.spin_up_source();
  const std::vector<float> low(4, -fish::kMaxDelta), high(4, fish::kMaxDelta);
  auto gait = make_trig_gait(bench::thrust_gait(), 4, low, high);
  cfd::StepTimers t0 = env.flow().timers();
  cfd::ParallelCounts c0 = cfd::parallel_counts();
  auto w0 = std::chrono::steady_clock::now();
  for (int n = 0; n < warmup + steps; ++n) {
    if (n == warmup)
      t0 = env.flow().timers(), c0 = cfd::parallel_counts(), w0 = std::chrono::steady_clock::now();
    const auto r = env.step(gait->act(obs, uint32_t(n), n * env.control_dt()).action);
    e.ret += r.reward;
    e.timed += n >= warmup;
    obs = r.obs;
    if (r.terminated) break;
  }
  e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const cfd::ParallelCounts c1 = cfd::parallel_counts();
  e.sync = {c1.regions - c0.regions, c1.barriers - c0.barriers};
  const cfd::StepTimers& t = env.flow().timers();
  e.substeps = t.steps - t0.steps;
  e.timers.measure_ns = t.measure_ns - t0.measure_ns;
  e.timers.momentum_ns = t.momentum_ns - t0.momentum_ns;
  e.timers.projection_ns = t.projection_ns - t0.projection_ns;
  e.timers.rest_ns = t.rest_ns - t0.rest_ns;
  e.timers.vcycles = t.vcycles - t0.vcycles;
  e.metrics = env.episode_metrics();
  e.end = env.flow().snapshot();
  return e;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

bool identical(const Episode& a, const Episode& b) {
  return same_bits(a.end.u, b.end.u) && same_bits(a.end.v, b.end.v) && same_bits(a.end.p, b.end.p) &&
         std::memcmp(&a.ret, &b.ret, sizeof a.ret) == 0 && a.metrics == b.metrics;
}

}  // namespace

FISHRL_BENCH(
    threads,
    "[--threads N] [--resolution R] [--steps S] [--warmup W] [--repeat K] [--min-cells C]: one fish "
    "episode on 1 and N flow-solver threads: wall ms per control step, ns per cell-substep, speed-up, "
    "bit-identity") {
  int threads = 2, res = 96, steps = 40, warmup = 5, repeat = 1;
  long min_cells = EnvRuntime{}.flow_parallel_min_cells;
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--threads") threads = std::stoi(args[i + 1]);
    if (args[i] == "--resolution") res = std::stoi(args[i + 1]);
    if (args[i] == "--steps") steps = std::stoi(args[i + 1]);
    if (args[i] == "--warmup") warmup = std::stoi(args[i + 1]);
    if (args[i] == "--repeat") repeat = std::stoi(args[i + 1]);
    if (args[i] == "--min-cells") min_cells = std::stol(args[i + 1]);
  }
  if (threads < 1 || threads > cfd::kMaxThreads || res < 8 || steps < 1 || warmup < 0 || repeat < 1 ||
      min_cells < 0) {
    std::fprintf(stderr,
                 "fishrl-bench threads: need 1 <= --threads <= %d, --resolution >= 8, --steps >= 1, "
                 "--warmup >= 0, --repeat >= 1, --min-cells >= 0\n",
                 cfd::kMaxThreads);
    return 2;
  }
  std::vector<int> counts = {1};
  if (threads > 1) counts.push_back(threads);
  std::map<int, Episode> best;
  bool same = true;
  Episode first;
  try {
    for (int k = 0; k < repeat; ++k)
      for (int n : counts) {
        EnvRuntime rt;
        rt.flow_threads = n;
        rt.flow_parallel_min_cells = min_cells;
        Episode e = run(res, rt, warmup, steps);
        if (k == 0 && n == 1) first = e;
        same = same && identical(first, e);
        if (!best.count(n) || e.wall_s < best[n].wall_s) best[n] = std::move(e);
      }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fishrl-bench threads: %s\n", e.what());
    return 2;
  }
  const cfd::Flow::Snapshot& s = first.end;
  const double cells = double(s.nx) * s.ny;
  std::printf(
      "fishrl-bench threads: fish at %d cells per L* (%dx%d), %d control steps (dt 0.01) of the 1.5 Hz "
      "thrust "
      "gait after %d untimed, from the developed flow at t = 1 (spin-up: %s); parallel_min_cells %ld; %s; "
      "best of %d; wall time\n",
      res, s.nx, s.ny, steps, warmup, first.spin_up, min_cells, cfd::openmp_spin_setting().c_str(), repeat);
  std::printf("%-8s %10s %16s %10s %9s | %8s %8s %8s %8s | %8s\n", "threads", "ms/step", "ns/cell-substep",
              "substeps", "Vcyc/sub", "measure", "moment.", "project", "rest", "speed-up");
  const double base_ms = 1e3 * best[1].wall_s / std::max(1, best[1].timed);
  for (int n : counts) {
    const Episode& e = best[n];
    const double sub = double(std::max(1L, e.substeps));
    const double per = cells * sub;
    const double ms = 1e3 * e.wall_s / std::max(1, e.timed);
    std::printf("%-8d %10.3f %16.2f %10.2f %9.2f | %8.2f %8.2f %8.2f %8.2f | %8.3f\n", n, ms,
                1e9 * e.wall_s / per, sub / std::max(1, e.timed), double(e.timers.vcycles) / sub,
                e.timers.measure_ns / per, e.timers.momentum_ns / per, e.timers.projection_ns / per,
                e.timers.rest_ns / per, base_ms / ms);
  }
  std::printf(
      "split in ns per cell-substep (the flow's own timers: thread CPU time on 1 thread, wall time on "
      "more)\n");
  std::printf("%d threads bit-identical to 1 thread (u, v, p, return, metrics): %s\n", threads,
              same ? "yes" : "NO");
  if (threads > 1) {
    // The machine's share: what the regions and barriers cost here, and what its loops gain from N threads.
    const bench::MachineProbe probe = bench::probe_machine(threads);
    bench::print_probe(probe, stdout);
    const Episode& e = best[threads];
    const double per_step = 1.0 / std::max(1, e.timed);
    const double sync_ms =
        1e-3 * per_step *
        (double(e.sync.regions) * probe.fork_join_us + double(e.sync.barriers) * probe.barrier_us);
    const double ms = 1e3 * e.wall_s * per_step;
    std::printf(
        "sync on %d threads: %.0f regions and %.0f barriers a control step x this machine's costs = %.2f ms "
        "(%.0f %% of the step); speed-up without it %.2fx, against the bandwidth-bound triad's %.2fx\n",
        threads, double(e.sync.regions) * per_step, double(e.sync.barriers) * per_step, sync_ms,
        100 * sync_ms / ms, base_ms / std::max(1e-9, ms - sync_ms), probe.level0.gbs_n / probe.level0.gbs_1);
  }
  std::printf("target: speed-up >= 1.7 on 2 cores at 96 cells\n");
  return same ? 0 : 1;
}
