// Behaviour cloning (LibTorch): fit the policy's mean action to reference actions. Include only from torch
// TUs.
#pragma once
#include <torch/torch.h>

#include "actor_critic.h"
#include "config.pb.h"
#include "update_stats.h"

namespace fishrl::ppo {

struct BcBatch {
  torch::Tensor obs_seq;  // [N, K, D] raw observation windows
  torch::Tensor lengths;  // [N] int64
  torch::Tensor target;   // [N, A] reference actions, in the action box
};

// MSE(mean action in the box = squash(mean u), target), averaged over frames and action dimensions.
torch::Tensor bc_loss(policy::ActorCritic& net, const torch::Tensor& obs_seq, const torch::Tensor& lengths,
                      const torch::Tensor& target);

// cfg.epochs passes of Adam(cfg.learning_rate) over `train` in minibatches of cfg.minibatch_size (fresh
// permutation each epoch); the loss on train and on heldout is recorded before the first and after every
// epoch. Afterwards log_std is set to cfg.log_std_after (the exploration floor PPO starts from).
BcStats bc_fit(policy::ActorCritic& net, const BcBatch& train, const BcBatch& heldout, const BcConfig& cfg,
               at::Generator& gen);

}  // namespace fishrl::ppo
