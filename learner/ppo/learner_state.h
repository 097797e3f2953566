// Everything a PpoLearner owns (LibTorch; internal to fishrl_ppo and its tests).
#pragma once
#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <map>
#include <memory>
#include <string>

#include "actor_critic.h"
#include "config.pb.h"
#include "running_stats.h"

namespace fishrl::ppo {

struct LearnerState {
  PolicyConfig policy;
  PpoConfig ppo;
  BcConfig bc;
  int obs_dim = 0, act_dim = 0;
  std::vector<float> low, high;
  uint64_t total_steps = 0;
  std::string config_hash;  // crc32c of the policy, ppo and bc configs (hex)

  policy::ActorCritic net{nullptr};
  std::unique_ptr<torch::optim::Adam> opt;
  at::Generator gen;  // minibatch permutations, BC split
  RunningMeanStd obs_rms;
  RewardScaler reward_scaler{0.99, 10};

  uint64_t iteration = 0, global_step = 0, version = 0;
  bool has_best = false;
  double best_metric = 0;
};

// One checkpoint as bytes (framed with a CRC, magic "FRC1"): model (parameters + normaliser buffers), Adam
// state, observation and return statistics (double), episodes in flight of the reward scaler, the generator
// state, counters, best metric, architecture string, config hash and the caller's extras.
std::string encode_checkpoint(const LearnerState& s, const std::map<std::string, std::string>& extras);
// Restores s from bytes; throws std::runtime_error on a bad file or another architecture. Returns the extras.
std::map<std::string, std::string> decode_checkpoint(LearnerState& s, const std::string& bytes);

}  // namespace fishrl::ppo
