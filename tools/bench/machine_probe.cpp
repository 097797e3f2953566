#include "machine_probe.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace fishrl::bench {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Best of `rounds` timings of fn(), in seconds: the least disturbed run is the machine's own figure.
template <class F>
double best_of(int rounds, F&& fn) {
  double best = 1e30;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = Clock::now();
    fn();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

double fork_join_us(int n) {
  constexpr int kRegions = 2000;
  std::vector<long> touched(size_t(n) * 16, 0);  // one cache line a thread
  auto regions = [&] {
    for (int r = 0; r < kRegions; ++r) {
#pragma omp parallel num_threads(n)
      touched[size_t(omp_get_thread_num()) * 16] += 1;
    }
  };
  regions();  // the team is built on first use
  return 1e6 * best_of(5, regions) / kRegions;
}

double barrier_us(int n) {
  constexpr int kBarriers = 5000;
  auto barriers = [&] {
#pragma omp parallel num_threads(n)
    for (int b = 0; b < kBarriers; ++b) {
#pragma omp barrier
    }
  };
  barriers();
  return 1e6 * best_of(5, barriers) / kBarriers;
}

// A dependent chain of multiply-adds per thread: latency-bound, no memory traffic, so N real cores run N
// chains in the time one runs one.
double compute_speedup(int n) {
  constexpr long kLinks = 20'000'000;
  std::vector<double> out(size_t(n) * 8, 0);
  auto chains = [&](int team) {
#pragma omp parallel num_threads(team)
    {
      double x = 1.0 + 1e-3 * omp_get_thread_num();
      for (long k = 0; k < kLinks; ++k) x = x * 0.999999 + 1e-7;
      out[size_t(omp_get_thread_num()) * 8] = x;  // keeps the chain
    }
  };
  const double t1 = best_of(3, [&] { chains(1); });
  const double tn = best_of(3, [&] { chains(n); });
  return n * t1 / tn;
}

TriadRate triad(int n, double mb) {
  const long len = long(mb * 1e6 / sizeof(float));
  std::vector<float> a(static_cast<size_t>(len)), b(static_cast<size_t>(len), 1.0f),
      c(static_cast<size_t>(len), 2.0f);
  const long reps = std::max(2L, long(400e6 / (12.0 * double(len))));  // ~0.4 GB a timing
  // Each thread streams its own static share `reps` times inside one region: bandwidth, not fork cost.
  auto sweep = [&](int team) {
#pragma omp parallel num_threads(team)
    {
      const int t = omp_get_thread_num(), nt = omp_get_num_threads();
      const long i0 = len * t / nt, i1 = len * (t + 1) / nt;
      for (long r = 0; r < reps; ++r)
        for (long i = i0; i < i1; ++i) a[size_t(i)] = b[size_t(i)] + 0.5f * c[size_t(i)];
    }
  };
  // First touch by the same split as the timed loop, so each thread's share sits where it runs.
#pragma omp parallel num_threads(n)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    for (long i = len * t / nt; i < len * (t + 1) / nt; ++i)
      a[size_t(i)] = 0, b[size_t(i)] = 1, c[size_t(i)] = 2;
  }
  const double bytes = 3.0 * sizeof(float) * double(len) * double(reps);
  TriadRate t;
  t.mb_per_array = mb;
  sweep(1);
  t.gbs_1 = bytes / best_of(3, [&] { sweep(1); }) / 1e9;
  sweep(n);
  t.gbs_n = bytes / best_of(3, [&] { sweep(n); }) / 1e9;
  return t;
}

}  // namespace

MachineProbe probe_machine(int threads) {
  MachineProbe p;
  p.threads = std::max(2, threads);
  p.fork_join_us = fork_join_us(p.threads);
  p.barrier_us = barrier_us(p.threads);
  p.compute_speedup = compute_speedup(p.threads);
  p.cache = triad(p.threads, 0.5);
  p.level0 = triad(p.threads, 4);
  p.memory = triad(p.threads, 64);
  return p;
}

void print_probe(const MachineProbe& p, std::FILE* out) {
  std::fprintf(out,
               "machine, %d threads: fork+join %.2f us a region, barrier %.2f us; compute speed-up %.2fx\n",
               p.threads, p.fork_join_us, p.barrier_us, p.compute_speedup);
  for (const TriadRate* t : {&p.cache, &p.level0, &p.memory})
    std::fprintf(out, "machine, triad 3 x %g MB: %.1f GB/s on 1 thread, %.1f on %d: speed-up %.2fx\n",
                 t->mb_per_array, t->gbs_1, t->gbs_n, p.threads, t->gbs_n / t->gbs_1);
}

}  // namespace fishrl::bench
