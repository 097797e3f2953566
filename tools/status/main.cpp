// fishrl-status: a run's RUN/status.json as a table (stage, progress, ETA, rates, one row per worker).
//   fishrl-status RUN_DIR [--watch SECONDS] [--json]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

namespace {

std::string duration(const nlohmann::json& v) {
  if (!v.is_number()) return "-";
  const long s = std::lround(v.get<double>());
  char b[32];
  if (s >= 3600)
    std::snprintf(b, sizeof b, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else if (s >= 60)
    std::snprintf(b, sizeof b, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(b, sizeof b, "%lds", s);
  return b;
}

int print(const std::string& path, bool raw) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "fishrl-status: %s not found (is a learner running there? it writes it every 5 s)\n",
                 path.c_str());
    return 2;
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fishrl-status: %s: %s\n", path.c_str(), e.what());
    return 2;
  }
  if (raw) {
    std::printf("%s\n", j.dump(1).c_str());
    return 0;
  }
  auto num = [&](const char* k) { return j.value(k, 0.0); };
  auto cnt = [&](const char* k) { return j.value(k, uint64_t(0)); };
  const double prog = j["progress"].is_number() ? j["progress"].get<double>() : -1;
  std::printf("run %s  job %s  stage %s  (updated %s)\n", j.value("run", "").c_str(),
              j.value("job", "").c_str(), j.value("stage", "").c_str(), j.value("updated", "").c_str());
  std::printf("progress %s  ETA %s  uptime %s  %.0f frames/s  longest loop gap %.3f s\n",
              prog < 0 ? "-" : (std::to_string(int(std::lround(100 * prog))) + "%").c_str(),
              duration(j["eta_s"]).c_str(), duration(j["uptime_s"]).c_str(), num("frames_per_s"),
              num("longest_loop_gap_s"));
  std::printf(
      "episodes %lu accepted, %lu abandoned; leases %lu out, %lu queued, %lu reissued; workers lost %lu\n",
      cnt("episodes_accepted"), cnt("episodes_abandoned"), cnt("leases_in_flight"), cnt("leases_queued"),
      cnt("reissued"), cnt("workers_lost"));
  if (cnt("bad_messages") || cnt("chunks_dropped") || cnt("send_failures"))
    std::printf("bad messages %lu, chunks dropped %lu, send failures %lu\n", cnt("bad_messages"),
                cnt("chunks_dropped"), cnt("send_failures"));
  std::printf("%s\n\n", j.value("status", "").c_str());
  std::printf("%-28s %-16s %8s %-9s %8s %10s %5s %8s\n", "worker", "host", "pid", "state", "episodes",
              "last seen", "lost", "reissued");
  for (const auto& w : j["workers"]) {
    const std::string state = !w.value("connected", true) ? "gone"
                              : w.value("busy", false)    ? "episode"
                                                          : "idle";
    std::printf("%-28s %-16s %8u %-9s %8lu %9.1fs %5lu %8lu\n", w.value("id", "").c_str(),
                w.value("host", "").c_str(), w.value("pid", 0u), state.c_str(),
                w.value("episodes", uint64_t(0)), w.value("last_seen_s_ago", 0.0),
                w.value("lost", uint64_t(0)), w.value("reissued", uint64_t(0)));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fishrl-status: a run's status.json as a table"};
  std::string run;
  double watch = 0;
  bool raw = false;
  app.add_option("run_dir", run, "the run directory (or its status.json)")->required();
  app.add_option("--watch", watch, "refresh every this many seconds until Ctrl-C")
      ->check(CLI::Range(0.5, 3600.0));
  app.add_flag("--json", raw, "print the JSON itself");
  CLI11_PARSE(app, argc, argv);
  const std::string path =
      std::filesystem::is_directory(run) ? (std::filesystem::path(run) / "status.json").string() : run;
  if (watch <= 0) return print(path, raw);
  for (;;) {
    if (isatty(1)) std::printf("\033[H\033[2J");
    print(path, raw);
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::duration<double>(watch));
  }
}
