#include "learner_options.h"

#include "env_shape.h"

namespace fishrl {

ppo::LearnerOptions learner_options(const RunConfig& cfg) {
  const EnvShape shape = env_shape(cfg.env());
  ppo::LearnerOptions lo;
  lo.policy = cfg.policy();
  lo.ppo = cfg.ppo();
  lo.bc = cfg.bc();
  lo.obs_dim = shape.obs_dim;
  lo.act_dim = shape.act_dim;
  lo.low = shape.low;
  lo.high = shape.high;
  lo.seed = cfg.seed();
  lo.total_steps = cfg.job().total_steps();
  return lo;
}

}  // namespace fishrl
