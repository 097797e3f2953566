// The PpoLearner options a run config implies: policy, PPO and BC settings, the environment's shape and
// action box (from the config alone: common/env_shape.h), the seed and the learning-rate schedule's length.
#pragma once
#include "config.pb.h"
#include "ppo_learner.h"

namespace fishrl {

ppo::LearnerOptions learner_options(const RunConfig& cfg);

}  // namespace fishrl
