// fishrl-bench's registry: a benchmark is a named function of its command-line arguments.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace fishrl::bench {

using BenchFn = std::function<int(const std::vector<std::string>& args)>;

struct Entry {
  std::string help;
  BenchFn fn;
};

std::map<std::string, Entry>& registry();

// arg(args, key, def): the value of a `key=value` argument, else def.
inline std::string arg(const std::vector<std::string>& args, const std::string& key, const std::string& def) {
  for (auto& a : args)
    if (a.rfind(key + "=", 0) == 0) return a.substr(key.size() + 1);
  return def;
}

struct Register {
  Register(const std::string& name, const std::string& help, BenchFn fn) {
    registry()[name] = Entry{help, std::move(fn)};
  }
};

}  // namespace fishrl::bench

// Usage in bench_x.cpp:  FISHRL_BENCH(cfd, "ns per cell-step of the BDIM solver") { ... return 0; }
#define FISHRL_BENCH(name, help)                                               \
  static int bench_##name(const std::vector<std::string>& args);               \
  static ::fishrl::bench::Register register_##name(#name, help, bench_##name); \
  static int bench_##name([[maybe_unused]] const std::vector<std::string>& args)
