#include "learner_run.h"

#include <spdlog/spdlog.h>

#include <atomic>

#include "config_load.h"
#include "fish_config_check.h"
#include "learner_daemon.h"
#include "run_dir_guard.h"
#include "stop_signals.h"

namespace fishrl {
namespace {
// For the signal handler (one daemon per process); atomic, as a handler may run on any thread.
std::atomic<LearnerDaemon*> g_daemon{nullptr};
}  // namespace

int serve_job(const RunConfig& cfg, const std::string& run_dir, std::unique_ptr<Job> job) {
  LearnerDaemon daemon(cfg, run_dir, std::move(job));
  g_daemon = &daemon;
  install_stop_signals([] {
    if (LearnerDaemon* d = g_daemon.load()) d->stop();
  });
  const int rc = daemon.run();
  g_daemon = nullptr;
  return rc;
}

void check_env_config(const RunConfig& cfg) {
  if (!cfg.env().has_fish()) return;
  try {
    fish::check_fish_config(cfg.env().fish());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
}

int guarded_main(const std::function<int()>& body) {
  try {
    return body();
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const RunDirError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace fishrl
