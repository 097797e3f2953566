// What chooses actions inside an episode on a worker: a fixed linear rule, a trig gait, or a network.
#pragma once
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "config.pb.h"
#include "wire.pb.h"

namespace fishrl {

struct Action {
  std::vector<float> action;      // in the action box
  std::vector<float> raw_action;  // pre-squash sample (network policies), else = action
  float log_prob = 0;
  float value = 0;
};

class ActingPolicy {
 public:
  virtual ~ActingPolicy() = default;
  virtual void reset(uint64_t seed) = 0;
  // obs: the environment's observation; step: control step index; t: episode time (step * control_dt).
  virtual Action act(std::span<const float> obs, uint32_t step, double t) = 0;
  virtual uint64_t weights_version() const { return 0; }
};

// a = clamp(gain .* obs[i mod obs_dim] + bias + N(0, noise_std)); gain/bias given once broadcast.
std::unique_ptr<ActingPolicy> make_fixed_policy(const FixedPolicy& p, int act_dim, std::vector<float> low,
                                                std::vector<float> high);

// a_i = A_i cos(omega t + p_i), clamped to the box. Throws std::invalid_argument if sizes do not match.
std::unique_ptr<ActingPolicy> make_trig_gait(const TrigGait& g, int act_dim, std::vector<float> low,
                                             std::vector<float> high);

}  // namespace fishrl
