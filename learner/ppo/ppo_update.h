// The PPO update (LibTorch): one function, in CleanRL's order. Include only from torch TUs.
#pragma once
#include <torch/torch.h>

#include "actor_critic.h"
#include "config.pb.h"
#include "update_stats.h"

namespace fishrl::ppo {

// Everything the update needs, one row per frame.
struct PpoBatch {
  torch::Tensor obs_seq;     // [B, K, D] raw observation windows (see actor_critic.h)
  torch::Tensor lengths;     // [B] int64
  torch::Tensor raw_action;  // [B, A] pre-squash samples u
  torch::Tensor log_prob;    // [B] log-prob when acting
  torch::Tensor value;       // [B] value when acting
  torch::Tensor advantage;   // [B] GAE advantages
  torch::Tensor ret;         // [B] advantages + values
};

// update_epochs passes over the batch in num_minibatches minibatches (a fresh permutation each epoch):
//   ratio = exp(logp_new - logp_old); approx_kl = mean((ratio - 1) - log ratio); clipfrac = mean(|ratio-1| >
//   clip) A normalised per minibatch (norm_adv); pg_loss = mean(max(-A ratio, -A clamp(ratio, 1 -+ clip)))
//   v_loss = 0.5 mean(max((V-R)^2, (V_old + clamp(V - V_old, -+clip) - R)^2))   (clip_vloss; else 0.5
//   mean((V-R)^2)) loss = pg_loss - ent_coef * entropy + vf_coef * v_loss; clip the global grad norm; Adam
//   step at `lr`.
// Stops after an epoch whose last minibatch had approx_kl > target_kl (if target_kl > 0).
UpdateStats ppo_update(policy::ActorCritic& net, torch::optim::Adam& opt, const PpoBatch& batch,
                       const PpoConfig& cfg, double lr, at::Generator& gen);

}  // namespace fishrl::ppo
