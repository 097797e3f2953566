// Running statistics for normalisation (no LibTorch): observations (gymnasium RunningMeanStd) and rewards
// (divide by the running std of the discounted return, CleanRL / gymnasium NormalizeReward).
#pragma once
#include <cstdint>
#include <map>
#include <span>
#include <vector>

namespace fishrl::ppo {

// Mean and population variance of everything seen, merged batch by batch (Chan et al.):
//   init mean 0, var 1, count 1e-4;  delta = mean_b - mean, tot = count + n_b
//   mean += delta n_b / tot;  var = (var count + var_b n_b + delta^2 count n_b / tot) / tot;  count = tot
struct RunningMeanStd {
  explicit RunningMeanStd(int dim = 1, double epsilon = 1e-4);
  // rows: [n x dim] row-major
  void update(std::span<const float> rows);
  void update(std::span<const double> rows);
  int dim() const { return int(mean.size()); }

  std::vector<double> mean, var;
  double count;
};

// Reward scaling: per episode, R <- gamma R + r (R = 0 at the episode start), return_rms.update(R),
// r_scaled = clip(r / sqrt(return_rms.var + 1e-8), +-clip). No mean is subtracted. Episodes are keyed by id
// so fragments of one episode continue its return; an ended episode's return is forgotten.
class RewardScaler {
 public:
  RewardScaler(double gamma, double clip) : gamma_(gamma), clip_(clip) {}
  // Scales one fragment's rewards in place, in time order. first_step == 0 starts the episode's return anew.
  void scale(uint64_t episode_id, uint32_t first_step, bool episode_ends, std::span<float> rewards);
  double std() const;

  RunningMeanStd return_rms{1};
  std::map<uint64_t, double> running_return;  // episodes in flight

 private:
  double gamma_, clip_;
};

}  // namespace fishrl::ppo
