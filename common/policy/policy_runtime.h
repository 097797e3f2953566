// PolicyRuntime: the worker's side of the actor-critic, with no LibTorch in this header.
// Inference on the calling thread; one instance per episode stream (it keeps the observation history).
//
//   auto rt = PolicyRuntime::from_blob(cfg, obs_dim, act_dim, low, high, blob);  // throws std::runtime_error
//   rt->reset_episode(seed);                     // new episode: history cleared, noise reseeded
//   auto a = rt->act(obs, /*deterministic=*/false);  // obs as the env returned it (un-normalised)
//   env.step(a.action);  frame.raw_action = a.raw_action; frame.log_prob = a.log_prob; frame.value = a.value;
//
// Stochastic: u = mean + std * eps, eps ~ N(0, 1) from a std::mt19937_64 seeded by reset_episode;
// action = squash(u) in [low, high]; log_prob = log-density of u under the policy (with the tanh Jacobian
// for TANH, see actor_critic.h), value = critic's V. Deterministic: u = mean (evaluation).
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "config.pb.h"

namespace fishrl::policy {

class PolicyRuntime {
 public:
  struct Act {
    std::vector<float> action;      // applied action, in the box
    std::vector<float> raw_action;  // pre-squash sample u (store it in the frame)
    float log_prob = 0;
    float value = 0;
  };

  static std::unique_ptr<PolicyRuntime> from_blob(const PolicyConfig& cfg, int obs_dim, int act_dim,
                                                  std::vector<float> act_low, std::vector<float> act_high,
                                                  const std::string& blob);
  ~PolicyRuntime();
  PolicyRuntime(const PolicyRuntime&) = delete;
  PolicyRuntime& operator=(const PolicyRuntime&) = delete;

  // Replaces the weights (same architecture); keeps the history (the transformer's key/value caches are
  // recomputed from it, so the next steps are what the new weights give on the whole episode). Throws
  // std::runtime_error on a bad blob.
  void load(const std::string& blob);
  void reset_episode(uint64_t seed);
  Act act(std::span<const float> obs, bool deterministic);

  // Observations an action depends on: layers (K-1) + 1 for the transformer (1 for the MLP); a fragment cut
  // mid-episode carries context() - 1 of them as its history. Acting costs O(K) per step (key/value caches).
  int context() const;
  const std::string& architecture() const;  // see weights_blob.h

 private:
  struct Impl;
  explicit PolicyRuntime(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Fresh (untrained) weights for a config, seeded: CleanRL init (orthogonal, gain sqrt(2) hidden, 0.01 policy
// head, 1 value head), log-std = init_log_std, identity normaliser. Seeds LibTorch's global generator.
std::string initial_weights_blob(const PolicyConfig& cfg, int obs_dim, int act_dim,
                                 const std::vector<float>& low, const std::vector<float>& high,
                                 uint64_t seed);

// LibTorch thread pools: intra-op threads (and OpenBLAS threads, if OpenBLAS is the BLAS) at any time;
// inter-op threads on the first call only (LibTorch refuses later changes).
void set_torch_threads(int intra_op, int inter_op = 1);

}  // namespace fishrl::policy
