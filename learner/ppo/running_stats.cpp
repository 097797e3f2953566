#include "running_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fishrl::ppo {
namespace {

template <class T>
void merge(RunningMeanStd& s, std::span<const T> rows) {
  const size_t D = s.mean.size();
  if (rows.size() % D != 0) throw std::invalid_argument("RunningMeanStd::update: rows not a multiple of dim");
  const size_t n = rows.size() / D;
  if (n == 0) return;
  for (size_t j = 0; j < D; ++j) {
    double bm = 0;
    for (size_t i = 0; i < n; ++i) bm += rows[i * D + j];
    bm /= double(n);
    double bv = 0;
    for (size_t i = 0; i < n; ++i) {
      const double d = rows[i * D + j] - bm;
      bv += d * d;
    }
    bv /= double(n);
    const double delta = bm - s.mean[j], tot = s.count + double(n);
    s.mean[j] += delta * double(n) / tot;
    s.var[j] = (s.var[j] * s.count + bv * double(n) + delta * delta * s.count * double(n) / tot) / tot;
  }
  s.count += double(n);
}

}  // namespace

RunningMeanStd::RunningMeanStd(int dim, double epsilon)
    : mean(size_t(dim), 0.0), var(size_t(dim), 1.0), count(epsilon) {
  if (dim < 1) throw std::invalid_argument("RunningMeanStd: dim must be >= 1");
}

void RunningMeanStd::update(std::span<const float> rows) { merge(*this, rows); }
void RunningMeanStd::update(std::span<const double> rows) { merge(*this, rows); }

void RewardScaler::scale(uint64_t episode_id, uint32_t first_step, bool episode_ends,
                         std::span<float> rewards) {
  double R = 0;
  if (first_step != 0) {
    auto it = running_return.find(episode_id);
    if (it != running_return.end()) R = it->second;
  }
  for (float& r : rewards) {
    R = gamma_ * R + r;
    const double one = R;
    return_rms.update(std::span<const double>(&one, 1));
    r = float(std::clamp(double(r) / std(), -clip_, clip_));
  }
  if (episode_ends)
    running_return.erase(episode_id);
  else
    running_return[episode_id] = R;
}

double RewardScaler::std() const { return std::sqrt(return_rms.var[0] + 1e-8); }

}  // namespace fishrl::ppo
