#include "trajectory_convert.h"

namespace fishrl {

ppo::Trajectory to_trajectory(const wire::EpisodeSpec& spec, const std::vector<wire::FrameChunk>& chunks) {
  ppo::Trajectory t;
  t.episode_id = spec.episode_id();
  for (const auto& c : chunks)
    for (const auto& f : c.frames()) {
      t.obs.insert(t.obs.end(), f.obs().begin(), f.obs().end());
      t.action.insert(t.action.end(), f.action().begin(), f.action().end());
      t.raw_action.insert(t.raw_action.end(), f.raw_action().begin(), f.raw_action().end());
      t.log_prob.push_back(f.log_prob());
      t.value.push_back(f.value());
      t.reward.push_back(f.reward());
      t.weights_version = f.weights_version() ? f.weights_version() - 1 : 0;
      t.terminated = f.terminated();
      t.truncated = f.truncated();
      if (f.next_obs_size()) t.next_obs.assign(f.next_obs().begin(), f.next_obs().end());
    }
  return t;
}

}  // namespace fishrl
