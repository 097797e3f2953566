// Normalisers against statistics of the whole data computed directly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "running_stats.h"

using fishrl::ppo::RewardScaler;
using fishrl::ppo::RunningMeanStd;

TEST(RunningMeanStd, MatchesBatchStatisticsOverUnevenBatches) {
  std::mt19937 rng(7);
  std::normal_distribution<float> n0(3.0f, 2.0f), n1(-1.0f, 0.5f);
  RunningMeanStd s(2);
  std::vector<float> all;
  const int sizes[] = {1, 7, 100, 3, 250, 1, 638};
  for (int b : sizes) {
    std::vector<float> batch;
    for (int i = 0; i < b; ++i) batch.push_back(n0(rng)), batch.push_back(n1(rng));
    s.update(std::span<const float>(batch));
    all.insert(all.end(), batch.begin(), batch.end());
  }
  const size_t N = all.size() / 2;
  // The prior (mean 0, var 1, weight 1e-4) is part of the pooled set.
  const double eps = 1e-4;
  for (int j = 0; j < 2; ++j) {
    double sum = 0;
    for (size_t i = 0; i < N; ++i) sum += all[2 * i + j];
    const double mean = sum / (N + eps);
    double m2 = eps * (1.0 + mean * mean);
    for (size_t i = 0; i < N; ++i) m2 += (all[2 * i + j] - mean) * (all[2 * i + j] - mean);
    EXPECT_NEAR(s.mean[j], mean, 1e-9 * std::abs(mean) + 1e-9);
    EXPECT_NEAR(s.var[j], m2 / (N + eps), 1e-9);
  }
  EXPECT_NEAR(s.count, N + eps, 1e-9);
}

namespace {
// Pooled variance of {prior} U xs, the prior being count 1e-4 at mean 0, var 1.
double pooled_var(const std::vector<double>& xs) {
  const double eps = 1e-4;
  double sum = 0;
  for (double x : xs) sum += x;
  const double mean = sum / (xs.size() + eps);
  double m2 = eps * (1.0 + mean * mean);
  for (double x : xs) m2 += (x - mean) * (x - mean);
  return m2 / (xs.size() + eps);
}
}  // namespace

TEST(RewardScaler, DividesByTheStdOfTheDiscountedReturn) {
  const double gamma = 0.5;
  RewardScaler sc(gamma, 1e9);
  std::vector<float> rew = {1, 2, -1, 4};
  auto scaled = rew;
  sc.scale(/*episode*/ 3, /*first_step*/ 0, /*ends*/ true, scaled);
  std::vector<double> returns;
  double R = 0;
  for (size_t t = 0; t < rew.size(); ++t) {
    R = gamma * R + rew[t];
    returns.push_back(R);
    EXPECT_NEAR(scaled[t], rew[t] / std::sqrt(pooled_var(returns) + 1e-8), 1e-4 * std::abs(scaled[t])) << t;
  }
  EXPECT_TRUE(sc.running_return.empty());  // the ended episode is forgotten
}

TEST(RewardScaler, FragmentsOfOneEpisodeContinueItsReturn) {
  std::vector<float> rew = {1, 2, -1, 4, 0.5f, 3};
  RewardScaler whole(0.9, 1e9), split(0.9, 1e9);
  auto a = rew;
  whole.scale(1, 0, true, a);
  std::vector<float> b1(rew.begin(), rew.begin() + 2), b2(rew.begin() + 2, rew.end());
  split.scale(1, 0, false, b1);
  EXPECT_EQ(split.running_return.size(), 1u);
  split.scale(1, 2, true, b2);
  b1.insert(b1.end(), b2.begin(), b2.end());
  for (size_t i = 0; i < rew.size(); ++i) EXPECT_FLOAT_EQ(a[i], b1[i]);
}

TEST(RewardScaler, NewEpisodeStartsFromZeroAndClips) {
  RewardScaler sc(0.9, 2.0);
  std::vector<float> e1 = {10, 10};
  sc.scale(1, 0, false, e1);  // episode 1 still running (R = 19)
  std::vector<float> e2 = {1};
  sc.scale(2, 0, true, e2);  // episode 2: R = 1, not 0.9*19 + 1
  // returns seen: 10, 19, 1
  EXPECT_NEAR(e2[0], 1.0 / std::sqrt(pooled_var({10, 19, 1}) + 1e-8), 1e-5);
  EXPECT_FLOAT_EQ(e1[0], 2.0f);  // 10 / sqrt(~1e-4 var... ) clipped at +2
}
