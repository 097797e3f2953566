// fishrl-worker: connects to a learner and runs the episodes it leases, one at a time, until told to stop.
#include <CLI/CLI.hpp>
#include <cstdlib>

#include "cfd/grid.h"
#include "cfd/openmp_spin.h"
#include "fish/spin_up_cache.h"
#include "log.h"
#include "network_policy.h"
#include "stop_signals.h"
#include "worker_daemon.h"

namespace {
fishrl::WorkerDaemon* g_daemon = nullptr;
}  // namespace

int main(int argc, char** argv) {
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  CLI::App app{"fishrl-worker: a stateless episode runner"};
  fishrl::WorkerOptions opt;
  std::string level = "info";
  app.add_option("--connect", opt.endpoint, "learner endpoint, e.g. tcp://learner-host:5555")->required();
  app.add_option("--id", opt.id, "worker id (ZeroMQ routing id); default hostname:pid");
  // Flags of earlier versions, refused with what replaced them: the learner's config is the one source of
  // these settings (docs/service.md), and a worker flag could only disagree with it.
  for (const char* gone : {"--heartbeat-ms", "--liveness", "--reconnect-max-ms"})
    app.add_option_function<std::string>(gone,
                                         [gone](const std::string&) {
                                           throw CLI::ValidationError(
                                               gone,
                                               "is gone: workers take heartbeat, liveness and "
                                               "reconnect settings from the learner's network "
                                               "config; set them there");
                                         })
        ->group("");
  std::string server_key, key;
  auto* sk = app.add_option("--server-key", server_key, "CURVE: the learner's public key file (its .pub)");
  auto* k =
      app.add_option("--key", key, "CURVE: this worker's key pair (fishrl-keys gen), allowed by the learner");
  sk->needs(k);
  k->needs(sk);
  app.add_option(
         "--threads", opt.env_runtime.flow_threads,
         "flow-solver threads per episode, 1..256 (default 1: training runs one worker per core; "
         "more for an evaluation or a long episode on an otherwise idle machine; the same results for "
         "any count)")
      ->check(CLI::Range(1, fishrl::cfd::kMaxThreads));
  app.add_flag("--persist", opt.persist, "on Shutdown keep waiting for the next learner (systemd daemons)");
  app.add_option("--log-level", level, "trace, debug, info, warn, error");
  std::string cache_dir;
  auto* cache_opt = app.add_option("--cache-dir", cache_dir,
                                   "developed fish flows kept here (\"\" = off); default $FISHRL_CACHE_DIR, "
                                   "$XDG_CACHE_HOME/fishrl or ~/.cache/fishrl");
  CLI11_PARSE(app, argc, argv);
  fishrl::cfd::short_openmp_spin(argv, opt.env_runtime.flow_threads);
  if (cache_opt->count()) fishrl::fish::set_spin_up_cache_dir(cache_dir);
  fishrl::init_logging("worker", level);
  if (!key.empty()) {
    try {
      opt.curve_key = fishrl::load_curve_key_pair(key);
      opt.curve_server_key = fishrl::load_curve_public_key(server_key);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
    spdlog::info("CURVE on: worker key {}, learner key {}", opt.curve_key->public_z85, opt.curve_server_key);
  }
  fishrl::init_worker_threads();  // LibTorch and OpenBLAS on one thread; --threads is the flow solver's only
  if (opt.env_runtime.flow_threads > 1)
    spdlog::info("flow solver on {} threads per episode ({})", opt.env_runtime.flow_threads,
                 fishrl::cfd::openmp_spin_setting());
  fishrl::WorkerDaemon daemon(opt, fishrl::network_policy_factory());
  g_daemon = &daemon;
  fishrl::install_stop_signals([] {
    if (g_daemon) g_daemon->stop();
  });
  try {
    return daemon.run();
  } catch (const std::exception& e) {
    spdlog::error("worker failed: {}", e.what());
    return 1;
  }
}
