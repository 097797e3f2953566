// fishrl-bench NAME [args]: runs one registered benchmark and prints its table.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench.h"
#include "cfd/openmp_spin.h"

namespace fishrl::bench {
std::map<std::string, Entry>& registry() {
  static std::map<std::string, Entry> r;
  return r;
}
}  // namespace fishrl::bench

int main(int argc, char** argv) {
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  auto& reg = fishrl::bench::registry();
  if (argc < 2 || reg.find(argv[1]) == reg.end()) {
    std::fprintf(stderr, "usage: fishrl-bench NAME [args]\nbenchmarks:\n");
    for (auto& [name, e] : reg) std::fprintf(stderr, "  %-12s %s\n", name.c_str(), e.help.c_str());
    return argc < 2 ? 2 : (std::fprintf(stderr, "unknown benchmark '%s'\n", argv[1]), 2);
  }
  // The solver benches on several threads run as the product does (cfd/openmp_spin.h).
  if (const std::string name = argv[1]; name == "threads" || name == "cfd" || name == "machine")
    fishrl::cfd::short_openmp_spin(argv, 2);
  std::vector<std::string> args(argv + 2, argv + argc);
  return reg[argv[1]].fn(args);
}
