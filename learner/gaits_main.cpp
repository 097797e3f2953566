// fishrl-gaits: the gait search (docs/gait-search.md) as its own command: a learner daemon whose job is
// GAITS whatever the config's job.mode says. Rerun with the same --run-dir to continue a stopped search.
#include <CLI/CLI.hpp>
#include <cstdlib>

#include "config_load.h"
#include "gaits_job.h"
#include "learner_run.h"
#include "log.h"
#include "run_dir_guard.h"

int main(int argc, char** argv) {
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  CLI::App app{
      "fishrl-gaits: brute-force search over trig gaits through the workers -> gaits.csv, pareto.csv"};
  std::string config_path, run_dir, bind, level = "info";
  app.add_option("--config", config_path, "RunConfig with env { fish {...} } and job { gait_search {...} }")
      ->required();
  app.add_option(
         "--run-dir", run_dir,
         "gaits.csv, pareto.csv, capture.fishrec; one of the same search is continued, one of another "
         "run refused")
      ->required();
  app.add_option("--bind", bind, "ZeroMQ endpoint to bind, overrides network.bind");
  app.add_option("--log-level", level, "trace, debug, info, warn, error");
  CLI11_PARSE(app, argc, argv);
  fishrl::init_logging("gaits", level);
  return fishrl::guarded_main([&] {
    // Forced before the checks, so the GAITS rules (a fish env, a gait_search) are judged with file:line.
    fishrl::RunConfig cfg = fishrl::load_config_file(config_path, [&](fishrl::RunConfig& c) {
      c.mutable_job()->set_mode(fishrl::JobConfig::GAITS);
      if (!bind.empty()) c.mutable_network()->set_bind(bind);
    });
    fishrl::check_env_config(cfg);
    fishrl::check_run_dir(run_dir, cfg, fishrl::RunStart::kNew);  // a gait search's own dir continues
    return fishrl::serve_job(cfg, run_dir, fishrl::make_gaits_job(cfg, run_dir));
  });
}
