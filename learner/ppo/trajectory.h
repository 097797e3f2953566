// Trajectory: one fragment of one episode as the learner trains on it (no LibTorch here).
//
// Rows are time steps t = 0..T-1 of the fragment; matrices are row-major. A fragment may be a whole episode,
// its start, its middle or its end. The learner bootstraps from next_obs unless the fragment ends by
// termination.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fishrl::ppo {

struct Trajectory {
  uint64_t episode_id = 0;
  uint32_t first_step = 0;       // episode step of row 0 (0: the fragment starts the episode)
  uint64_t weights_version = 0;  // weights version that acted

  std::vector<float> history;     // [H x obs_dim] observations before row 0 in the same episode, oldest first
                                  // (the transformer's context; H <= K-1 is enough; empty at episode start)
  std::vector<float> obs;         // [T x obs_dim] raw env observation each action was taken on
  std::vector<float> action;      // [T x act_dim] action as applied (in the box) — BC targets
  std::vector<float> raw_action;  // [T x act_dim] pre-squash Gaussian sample u
  std::vector<float> log_prob;    // [T] log-density of raw_action when acting
  std::vector<float> value;       // [T] critic value when acting
  std::vector<float> reward;      // [T] raw env reward

  bool terminated = false;      // the last step ended the episode for real (no bootstrap)
  bool truncated = false;       // the last step hit the time limit (bootstrap from next_obs)
  std::vector<float> next_obs;  // [obs_dim] observation after the last step; needed unless terminated.
                                // A fragment cut mid-episode: the next frame's obs (or drop the last frame
                                // and use its obs).

  size_t size() const { return reward.size(); }
  bool episode_ends() const { return terminated || truncated; }
};

}  // namespace fishrl::ppo
