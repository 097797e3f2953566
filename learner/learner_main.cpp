// fishrl-learner: serves episodes to workers, accepts their frames, trains, and writes the run directory.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdlib>

#include "checkpoint.h"
#include "config_load.h"
#include "default_config.h"
#include "eval_job.h"
#include "job.h"
#include "job_factory.h"
#include "learner_run.h"
#include "log.h"
#include "pipeline_job.h"
#include "ppo_job.h"
#include "run_dir_guard.h"

int main(int argc, char** argv) {
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  CLI::App app{"fishrl-learner: the learner daemon (one per run)"};
  std::string config_path, run_dir = "runs/latest", bind, level = "info";
  app.add_option("--config", config_path,
                 "RunConfig in protobuf text format (deploy/configs/*.pbtxt); default: the embedded "
                 "quick.pbtxt (the quick pipeline)");
  app.add_option("--run-dir", run_dir,
                 "where capture, metrics and checkpoints go; one that holds a run is refused (see --resume)");
  app.add_option("--bind", bind, "ZeroMQ endpoint to bind, overrides network.bind");
  std::string resume, eval;
  uint32_t eval_episodes = 5;
  auto* resume_opt = app.add_option(
      "--resume", resume,
      "continue the run in this directory (or start it there with --config if it holds none yet): PPO from "
      "its latest checkpoint; a PIPELINE keeps its finished gaits and BC; GAITS skips finished gaits");
  app.add_option("--eval", eval,
                 "evaluate this checkpoint (deterministic episodes through the workers), print JSON")
      ->excludes(resume_opt);
  app.add_option("--eval-episodes", eval_episodes, "episodes for --eval")->check(CLI::Range(1u, 100000u));
  app.add_option("--log-level", level, "trace, debug, info, warn, error");
  CLI11_PARSE(app, argc, argv);
  fishrl::init_logging("learner", level);
  return fishrl::guarded_main([&] {
    if (!resume.empty()) {
      run_dir = resume;
      if (config_path.empty()) config_path = resume + "/config.pbtxt";
    }
    fishrl::RunConfig cfg =
        config_path.empty() ? fishrl::parse_config_text(fishrl::kDefaultConfigText, "<embedded quick.pbtxt>")
                            : fishrl::load_config_file(config_path);
    if (!bind.empty()) cfg.mutable_network()->set_bind(bind);
    fishrl::check_env_config(cfg);
    // Before any job is made: jobs open their files in the run dir as they are built.
    fishrl::check_run_dir(run_dir, cfg,
                          !eval.empty()    ? fishrl::RunStart::kEval
                          : resume.empty() ? fishrl::RunStart::kNew
                                           : fishrl::RunStart::kResume);
    std::unique_ptr<fishrl::Job> job;
    if (!eval.empty()) {
      job = fishrl::make_eval_job(cfg, eval, eval_episodes);
    } else if (!resume.empty() && cfg.job().mode() == fishrl::JobConfig::PPO) {
      // A run killed before its first checkpoint saved nothing to continue from: it starts over in place.
      const bool saved = !fishrl::ppo::latest_checkpoint(run_dir).empty();
      if (!saved)
        spdlog::info("--resume {}: no PPO checkpoint there yet; PPO starts at its first iteration", run_dir);
      job = fishrl::make_ppo_job(cfg, fishrl::PpoJobOptions{run_dir, saved, ""});
    } else if (!resume.empty() && cfg.job().mode() == fishrl::JobConfig::PIPELINE) {
      job = fishrl::make_pipeline_job(cfg, run_dir, true);
    } else {
      job = fishrl::make_job(cfg, run_dir);  // GAITS resumes from run_dir by itself
    }
    return fishrl::serve_job(cfg, run_dir, std::move(job));
  });
}
