// openmp_spin_probe THREADS: calls short_openmp_spin for THREADS and prints how many times this program
// started and the GOMP_SPINCOUNT it ends with ("runs=2 spin=3000"); test_openmp_spin runs it.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cfd/openmp_spin.h"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const char* runs_env = std::getenv("FISHRL_PROBE_RUNS");
  const int runs = (runs_env ? std::atoi(runs_env) : 0) + 1;
  setenv("FISHRL_PROBE_RUNS", std::to_string(runs).c_str(), 1);  // an exec keeps the environment
  fishrl::cfd::short_openmp_spin(argv, std::atoi(argv[1]));
  const char* spin = std::getenv("GOMP_SPINCOUNT");
  std::printf("runs=%d spin=%s\n", runs, spin ? spin : "-");
  return 0;
}
