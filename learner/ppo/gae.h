// Generalised advantage estimation (Schulman et al. 2016), with termination and truncation kept apart.
#pragma once
#include <span>
#include <vector>

namespace fishrl::ppo {

struct GaeResult {
  std::vector<float> advantages;
  std::vector<float> returns;  // advantages + values: the TD(lambda) value targets
};

// General form over T steps, s'_t the true next state of step t:
//   delta_t = r_t + gamma * (1 - terminated_t) * V(s'_t) - V(s_t)
//   A_t     = delta_t + gamma * lambda * (1 - ended_t) * A_{t+1},   A_T = 0
// ended_t = the episode ended at step t (terminated or truncated). next_values[t] = V(s'_t).
GaeResult gae(std::span<const float> rewards, std::span<const float> values,
              std::span<const float> next_values, std::span<const bool> terminated,
              std::span<const bool> ended, double gamma, double lambda);

// One fragment of one episode: V(s'_t) = values[t+1] inside, bootstrap_value = V(next_obs) after the last
// step. terminated: no bootstrap; truncated or a fragment end: bootstrap from bootstrap_value (the two differ
// only in whether the episode goes on, which does not matter inside one fragment).
GaeResult gae_fragment(std::span<const float> rewards, std::span<const float> values, float bootstrap_value,
                       bool terminated, double gamma, double lambda);

}  // namespace fishrl::ppo
