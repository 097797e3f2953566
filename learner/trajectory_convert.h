// Frames as they came over the wire -> the learner's Trajectory (one whole episode, in step order).
#pragma once
#include <vector>

#include "trajectory.h"
#include "wire.pb.h"

namespace fishrl {

// weights_version is the frames' wire version minus one (wire versions start at 1; wire_weights.h).
ppo::Trajectory to_trajectory(const wire::EpisodeSpec& spec, const std::vector<wire::FrameChunk>& chunks);

}  // namespace fishrl
