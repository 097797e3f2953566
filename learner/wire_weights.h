// A learner's current policy as the wire::Weights message workers are sent: weights version, architecture,
// blob and its checksum.
#pragma once
#include <cstdint>

#include "config.pb.h"
#include "ppo_learner.h"
#include "wire.pb.h"

namespace fishrl {

// Wire versions start at 1 (0 means "no network" on the wire); the learner's own count starts at 0.
uint64_t wire_version(const ppo::PpoLearner& L);

wire::Weights make_weights(const ppo::PpoLearner& L, const PolicyConfig& pc);

}  // namespace fishrl
