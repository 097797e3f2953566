#include "job_factory.h"

#include <stdexcept>
#include <string>

#include "bc_job.h"
#include "gaits_job.h"
#include "pipeline_job.h"
#include "ppo_job.h"

namespace fishrl {

std::unique_ptr<Job> make_job(const RunConfig& cfg, const std::string& run_dir) {
  switch (cfg.job().mode()) {
    case JobConfig::ROLLOUT:
      return make_rollout_job(cfg);
    case JobConfig::PPO:
      return make_ppo_job(cfg, PpoJobOptions{run_dir, false, ""});
    case JobConfig::BC:
      return make_bc_job(cfg, run_dir);
    case JobConfig::PIPELINE:
      return make_pipeline_job(cfg, run_dir);
    case JobConfig::GAITS:
      return make_gaits_job(cfg, run_dir);
    default:
      break;
  }
  throw std::invalid_argument("job.mode " + std::to_string(int(cfg.job().mode())) +
                              " is not a mode this learner knows");
}

}  // namespace fishrl
