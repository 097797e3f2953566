#include "update_stats.h"

namespace fishrl::ppo {

std::vector<std::pair<std::string, double>> UpdateStats::named() const {
  std::vector<std::pair<std::string, double>> v = {
      {"charts/learning_rate", learning_rate},
      {"losses/value_loss", value_loss},
      {"losses/policy_loss", policy_loss},
      {"losses/entropy", entropy},
      {"losses/old_approx_kl", old_approx_kl},
      {"losses/approx_kl", approx_kl},
      {"losses/clipfrac", clipfrac},
      {"losses/explained_variance", explained_variance},
      {"losses/grad_norm", grad_norm},
      {"losses/first_ratio_dev", first_minibatch_max_abs_ratio_minus_1},
      {"losses/epochs_run", double(epochs_run)},
      {"charts/reward_std", reward_std},
      {"charts/action_std", action_std_mean},
      {"train/version_diff_avg", version_lag_mean},
      {"train/version_diff_max", version_lag_max},
      {"train/frames", double(frames)},
      {"charts/iteration", double(iteration)},
      {"charts/global_step", double(global_step)},
      {"weights/version", double(weights_version)}};
  // Only where it ran (the first update, when asked): the column is then in progress.csv's header.
  if (critic_warmup_loss >= 0) v.push_back({"losses/critic_warmup_loss", critic_warmup_loss});
  return v;
}

std::vector<std::pair<std::string, double>> BcStats::named() const {
  std::vector<std::pair<std::string, double>> v;
  if (!train_loss.empty()) v.push_back({"bc/train_loss", train_loss.back()});
  if (!heldout_loss.empty()) v.push_back({"bc/heldout_loss", heldout_loss.back()});
  v.push_back({"bc/train_frames", double(train_frames)});
  v.push_back({"bc/heldout_frames", double(heldout_frames)});
  v.push_back({"bc/log_std_after", log_std_after});
  return v;
}

}  // namespace fishrl::ppo
