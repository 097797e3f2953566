// The PPO update (LibTorch): one function, in CleanRL's order. Include only from torch TUs.
#pragma once
#include <torch/torch.h>

#include "actor_critic.h"
#include "config.pb.h"
#include "update_stats.h"

namespace fishrl::ppo {

// Everything the update needs. Minibatches are drawn over UNITS: for the MLP a unit is one frame (its window
// of one observation); for the transformer a unit is a segment of an episode fragment, one sequence whose
// tokens first..first+count-1 are its frames, preceded by up to R-1 tokens of context (CleanRL's recurrent
// PPO: minibatches of sequences, advantages and returns per frame). Per-frame tensors are in unit order.
struct PpoBatch {
  torch::Tensor obs_seq;  // [U, S, D] raw observations (windows, or right-padded segment sequences)
  torch::Tensor lengths;  // [U] int64 tokens in each row
  torch::Tensor first;    // [U] int64 segments: token of the unit's first frame (undefined: one frame/unit)
  torch::Tensor count;    // [U] int64 segments: frames in the unit
  torch::Tensor offset;   // [U] int64 segments: index of the unit's first frame in the per-frame tensors
  torch::Tensor raw_action;  // [B, A] pre-squash samples u
  torch::Tensor log_prob;    // [B] log-prob when acting
  torch::Tensor value;       // [B] value when acting
  torch::Tensor advantage;   // [B] GAE advantages
  torch::Tensor ret;         // [B] advantages + values
};

// The policy's outputs for the frames of the units `idx`: {mean [F, A], value [F]} and the frames' indices
// [F] into the per-frame tensors. One forward pass per unit (a whole segment at once for the transformer).
struct MinibatchOut {
  policy::PolicyOut out;
  torch::Tensor frames;
};
MinibatchOut minibatch_forward(policy::ActorCritic& net, const torch::Tensor& obs_seq,
                               const torch::Tensor& lengths, const torch::Tensor& first,
                               const torch::Tensor& count, const torch::Tensor& offset,
                               const torch::Tensor& idx);

// update_epochs passes over the batch in num_minibatches minibatches (a fresh permutation each epoch):
//   ratio = exp(logp_new - logp_old); approx_kl = mean((ratio - 1) - log ratio); clipfrac = mean(|ratio-1| >
//   clip) A normalised per minibatch (norm_adv); pg_loss = mean(max(-A ratio, -A clamp(ratio, 1 -+ clip)))
//   v_loss = 0.5 mean(max((V-R)^2, (V_old + clamp(V - V_old, -+clip) - R)^2))   (clip_vloss; else 0.5
//   mean((V-R)^2)) loss = pg_loss - ent_coef * entropy + vf_coef * v_loss; clip the global grad norm; Adam
//   step at `lr`.
// Stops after an epoch whose last minibatch had approx_kl > target_kl (if target_kl > 0).
UpdateStats ppo_update(policy::ActorCritic& net, torch::optim::Adam& opt, const PpoBatch& batch,
                       const PpoConfig& cfg, double lr, at::Generator& gen);

// The current critic's value of every frame of the batch ([B], frame order), without gradients.
torch::Tensor batch_values(policy::ActorCritic& net, const PpoBatch& batch);

// One epoch of the value loss alone, 0.5 mean((V - R)^2) against batch.ret, over num_minibatches minibatches
// (a fresh permutation), stepping `critic_opt` (the critic's parameters only); returns the mean loss.
double critic_epoch(policy::ActorCritic& net, torch::optim::Adam& critic_opt, const PpoBatch& batch,
                    const PpoConfig& cfg, at::Generator& gen);

}  // namespace fishrl::ppo
