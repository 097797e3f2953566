// What one PPO update or one behaviour-cloning fit reports (no LibTorch). Names follow CleanRL.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace fishrl::ppo {

struct UpdateStats {
  // CleanRL's logged quantities (means over the minibatches of the last epoch run, as CleanRL logs the last).
  double policy_loss = 0, value_loss = 0, entropy = 0, old_approx_kl = 0, approx_kl = 0, clipfrac = 0;
  double explained_variance = 0, learning_rate = 0, grad_norm = 0;
  // Extras.
  double first_minibatch_max_abs_ratio_minus_1 = 0;  // |ratio - 1| on the first minibatch: 0 to round-off
                                                     // when the frames came from the current weights
  int epochs_run = 0;                                // < update_epochs when target_kl stopped early
  uint64_t frames = 0, trajectories = 0;
  double reward_std = 1;                             // running return std the rewards were divided by
  double version_lag_mean = 0, version_lag_max = 0;  // weights versions between acting and this update
  double action_std_mean = 0;                        // mean exp(log_std) after the update
  double critic_warmup_loss = -1;                    // value loss after ppo.critic_warmup_epochs; -1: none
  // Counters after the update.
  uint64_t iteration = 0, global_step = 0, weights_version = 0;

  // (tag, value) pairs with CleanRL / TensorBoard names: "losses/policy_loss", "charts/learning_rate", ...
  std::vector<std::pair<std::string, double>> named() const;
};

struct BcStats {
  std::vector<double>
      train_loss;  // per epoch, MSE over the training frames after the epoch (index 0: before)
  std::vector<double> heldout_loss;  // per epoch, over the held-out frames (empty if nothing is held out)
  uint64_t train_frames = 0, heldout_frames = 0;
  double log_std_after = 0;
  std::vector<std::pair<std::string, double>> named() const;  // "bc/train_loss", "bc/heldout_loss", ...
};

}  // namespace fishrl::ppo
