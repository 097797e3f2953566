// A trained policy from disk, as the weights a worker would be sent: a learner checkpoint (ckpt_*.fishckpt,
// best.fishckpt), a run directory (its latest checkpoint) or a bare weights blob (magic "FRW1").
#pragma once
#include <string>

#include "config.pb.h"
#include "wire.pb.h"

namespace fishrl::tools {

// Loads `path` for the policy and environment `cfg` describes (the architecture must match: a checkpoint from
// another run's config is refused). A checkpoint gives the same weights `fishrl-learner --eval` sends from it
// (ppo::load_checkpoint_policy). Throws std::runtime_error whose message names the path and what is wrong
// (missing, unreadable, truncated, another architecture).
wire::Weights load_policy_weights(const std::string& path, const RunConfig& cfg);

}  // namespace fishrl::tools
