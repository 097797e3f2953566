// What this machine charges a multi-threaded solver, measured in a few hundred ms: the cost of an OpenMP
// fork and join and of a barrier, and how much faster N threads run a compute-bound and a bandwidth-bound
// loop than one. A thread speed-up below its target reads differently on a machine whose cores share a
// narrow memory path or whose fork costs µs (docs/cfd.md, "Session 16, another machine").
#pragma once
#include <cstdio>

namespace fishrl::bench {

struct TriadRate {
  double mb_per_array = 0;      // three arrays of this size: a = b + s c
  double gbs_1 = 0, gbs_n = 0;  // GB/s (24 B an element) on one and on N threads
};

struct MachineProbe {
  int threads = 1;
  double fork_join_us = 0;          // one `omp parallel` region of N threads with almost no work
  double barrier_us = 0;            // one barrier among N threads
  double compute_speedup = 0;       // N dependent multiply-add chains on N threads against one on one thread
  TriadRate cache, level0, memory;  // 3 x 0.5 MB, 3 x 4 MB (about a 96-cell level 0), 3 x 64 MB
};

// probe_machine(N): every figure above on N threads (N >= 2), about 1-2 s of wall time.
MachineProbe probe_machine(int threads);

// print_probe(p, out): the probe as a few lines, each naming what it measured.
void print_probe(const MachineProbe& p, std::FILE* out);

}  // namespace fishrl::bench
