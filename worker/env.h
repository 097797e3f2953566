// Environment: what a worker runs an episode in. reset(seed) -> obs; step(action) -> StepResult.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "config.pb.h"

namespace fishrl {

struct StepResult {
  std::vector<float> obs;  // observation after the step
  double reward = 0;
  std::map<std::string, float> reward_terms;  // parts of the reward, summing to it
  bool terminated = false;                    // a true end (early stop): no bootstrap
  bool truncated = false;                     // time limit: bootstrap from obs
  std::string early_stop;                     // reason when terminated early, else empty
  std::map<std::string, float> info;          // physics numbers for the frame
};

class Env {
 public:
  virtual ~Env() = default;
  virtual int obs_dim() const = 0;
  virtual int act_dim() const = 0;
  // Action box: actions are clipped to [low, high] per dimension.
  virtual std::vector<float> action_low() const = 0;
  virtual std::vector<float> action_high() const = 0;
  // Time between actions in the environment's own units (trig gaits are functions of step * control_dt).
  virtual double control_dt() const = 0;
  virtual std::vector<float> reset(uint64_t seed) = 0;
  // The caller guarantees action.size() == act_dim(); values outside the box are clipped by the env.
  virtual StepResult step(std::span<const float> action) = 0;
  // Episode-level figures once the episode is over (e.g. C_T, eta, St for the fish); empty by default.
  virtual std::map<std::string, double> episode_metrics() const { return {}; }
};

// How this process runs an environment, beside its config: what the machine offers, never a setting of the
// experiment (so never in a config), and it never changes a result.
struct EnvRuntime {
  int flow_threads = 1;                 // the fish's flow-solver threads (cfd::FlowParams::threads)
  long flow_parallel_min_cells = 8192;  // its loops over fewer cells stay on one thread (a tuning knob)
};

// Builds the environment an EnvConfig names; throws std::invalid_argument with a message naming the field.
std::unique_ptr<Env> make_env(const EnvConfig& cfg, const EnvRuntime& runtime = {});

}  // namespace fishrl
