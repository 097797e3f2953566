// fishrl-bench machine [--threads N]: what this machine charges N threads (machine_probe.h): fork and join,
// barrier, and the N-thread speed-ups of a compute-bound and of three bandwidth-bound loops. Wall time; run
// it on an otherwise idle machine, beside fishrl-bench threads and tools/bench/scaling.sh.
#include <cstdio>
#include <string>

#include "bench.h"
#include "machine_probe.h"

FISHRL_BENCH(machine,
             "[--threads N]: this machine's fork+join and barrier cost and its N-thread speed-ups on a "
             "compute-bound and a bandwidth-bound loop (what a thread speed-up target meets here)") {
  int threads = 2;
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--threads") threads = std::stoi(args[i + 1]);
  if (threads < 2 || threads > 256) {
    std::fprintf(stderr, "fishrl-bench machine: --threads must be 2..256 (got %d)\n", threads);
    return 2;
  }
  fishrl::bench::print_probe(fishrl::bench::probe_machine(threads), stdout);
  return 0;
}
