// A learner's current policy as the wire::Weights message workers are sent: weights version, architecture,
// blob and its checksum.
#pragma once
#include <cstdint>
#include <string>

#include "config.pb.h"
#include "ppo_learner.h"
#include "wire.pb.h"

namespace fishrl {

// Wire versions start at 1 (0 means "no network" on the wire); the learner's own count starts at 0.
uint64_t wire_version(const ppo::PpoLearner& L);

wire::Weights make_weights(const ppo::PpoLearner& L, const PolicyConfig& pc);
// The same from a policy read straight off a checkpoint (ppo::load_checkpoint_policy): its learner count and
// blob.
wire::Weights make_weights(uint64_t learner_version, std::string blob, const PolicyConfig& pc);

}  // namespace fishrl
