// The actor-critic: log-prob and entropy against closed forms, masks, weight blobs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "actor_critic.h"
#include "policy_runtime.h"
#include "weights_blob.h"

using fishrl::PolicyConfig;
using fishrl::policy::ActorCritic;
using V = std::vector<float>;

namespace {

PolicyConfig config(PolicyConfig::Arch arch, PolicyConfig::Squash squash) {
  PolicyConfig c;
  c.set_arch(arch);
  c.set_squash(squash);
  c.set_history(6);
  c.set_d_model(16);
  c.set_heads(2);
  c.set_layers(2);
  c.set_feedforward(32);
  return c;
}

}  // namespace

TEST(ActorCritic, ClipLogProbIsTheGaussianDensityOfTheRawSample) {
  ActorCritic net(config(PolicyConfig::MLP, PolicyConfig::CLIP), 3, 2, V{-1, -2}, V{1, 2});
  {
    torch::NoGradGuard g;
    net->log_std.copy_(torch::tensor({-0.3f, 0.4f}));
  }
  auto mean = torch::tensor({{0.2f, -1.0f}, {3.0f, 0.5f}});
  auto raw = torch::tensor({{0.1f, 2.5f}, {-4.0f, 0.5f}});
  auto lp = net->log_prob(mean, raw);
  const double ls[2] = {-0.3, 0.4};
  for (int n = 0; n < 2; ++n) {
    double want = 0;
    for (int i = 0; i < 2; ++i) {
      const double s = std::exp(ls[i]), d = raw[n][i].item<double>() - mean[n][i].item<double>();
      want += -d * d / (2 * s * s) - std::log(s) - 0.5 * std::log(2 * M_PI);
    }
    EXPECT_NEAR(lp[n].item<double>(), want, 1e-5);
  }
  // Entropy: sum_i 0.5 + 0.5 log(2 pi) + log sigma_i
  const double h = 2 * (0.5 + 0.5 * std::log(2 * M_PI)) + ls[0] + ls[1];
  EXPECT_NEAR(net->entropy(mean)[1].item<double>(), h, 1e-5);
  // Applied action: mid + half * clamp(u, -1, 1); mid = (0, 0), half = (1, 2)
  auto a = net->squash(raw);
  EXPECT_FLOAT_EQ(a[0][0].item<float>(), 0.1f);
  EXPECT_FLOAT_EQ(a[0][1].item<float>(), 2.0f);
  EXPECT_FLOAT_EQ(a[1][0].item<float>(), -1.0f);
  EXPECT_FLOAT_EQ(a[1][1].item<float>(), 1.0f);
}

TEST(ActorCritic, EntropyMatchesMonteCarloOfMinusLogProb) {
  ActorCritic net(config(PolicyConfig::MLP, PolicyConfig::CLIP), 3, 1, V{-1}, V{1});
  net->set_log_std(0.7);
  torch::manual_seed(3);
  auto mean = torch::full({200000, 1}, 0.3f);
  auto raw = mean + net->std() * torch::randn({200000, 1});
  EXPECT_NEAR((-net->log_prob(mean, raw)).mean().item<double>(), net->entropy(mean)[0].item<double>(), 0.01);
}

TEST(ActorCritic, TanhLogProbIsTheDensityOfTheAppliedAction) {
  // a = mid + half tanh(u), box [-2, 3]: p_A(a) = p_N(u) / (half (1 - tanh(u)^2)).
  ActorCritic net(config(PolicyConfig::MLP, PolicyConfig::TANH), 3, 1, V{-2}, V{3});
  net->set_log_std(-0.2);
  const double mid = 0.5, half = 2.5, mu = 0.4, s = std::exp(-0.2);
  for (double u : {-3.0, -0.5, 0.0, 0.7, 2.2}) {
    const double t = std::tanh(u);
    const double want = -(u - mu) * (u - mu) / (2 * s * s) - std::log(s) - 0.5 * std::log(2 * M_PI) -
                        std::log(half * (1 - t * t));
    auto lp = net->log_prob(torch::tensor({{float(mu)}}), torch::tensor({{float(u)}}));
    EXPECT_NEAR(lp.item<double>(), want, 2e-5) << u;
    EXPECT_NEAR(net->squash(torch::tensor({{float(u)}})).item<double>(), mid + half * t, 1e-6);
  }
  // The density integrates to 1 over the box (midpoint rule in a).
  const int n = 200000;
  std::vector<float> us(n);
  const double da = 5.0 / n;
  for (int i = 0; i < n; ++i) us[i] = float(std::atanh(((-2.0 + (i + 0.5) * da) - mid) / half));
  auto u = torch::from_blob(us.data(), {n, 1}, torch::kFloat);
  auto p = net->log_prob(torch::full({n, 1}, float(mu)), u).exp();
  EXPECT_NEAR(p.sum().item<double>() * da, 1.0, 1e-3);
}

TEST(ActorCritic, PaddedPositionsDoNotReachTheOutput) {
  torch::manual_seed(11);
  ActorCritic net(config(PolicyConfig::TRANSFORMER, PolicyConfig::TANH), 4, 2, V{-1, -1}, V{1, 1});
  net->set_obs_stats({0.5, -1, 2, 0}, {4, 1, 0.25, 9}, 100);
  torch::NoGradGuard g;
  auto x = torch::randn({3, 6, 4});
  auto len = torch::tensor({2L, 4L, 6L});
  auto out = net->forward(x, len);
  auto y = x.clone();
  y.index_put_({0, torch::indexing::Slice(2, 6)}, 100.0 * torch::randn({4, 4}));  // padding of sample 0
  y.index_put_({1, torch::indexing::Slice(4, 6)}, -50.0);                         // padding of sample 1
  auto out2 = net->forward(y, len);
  EXPECT_TRUE(torch::equal(out.mean, out2.mean));
  EXPECT_TRUE(torch::equal(out.value, out2.value));
  // ...but a real (past) observation does: the mask is not masking everything.
  auto z = x.clone();
  z.index_put_({0, 0}, torch::tensor({3.0f, 3.0f, 3.0f, 3.0f}));
  auto out3 = net->forward(z, len);
  EXPECT_FALSE(torch::allclose(out.mean[0], out3.mean[0]));
  EXPECT_TRUE(torch::equal(out.mean[1], out3.mean[1]));
}

TEST(ActorCritic, CausalMaskKeepsLaterInputsFromEarlierPositions) {
  torch::manual_seed(12);
  auto cfg = config(PolicyConfig::TRANSFORMER, PolicyConfig::TANH);
  fishrl::policy::Trunk trunk(cfg, 4);
  torch::NoGradGuard g;
  auto x = torch::randn({2, 6, 4});
  auto h = trunk->forward_sequence(x);
  auto y = x.clone();
  y.index_put_({torch::indexing::Slice(), 3},
               torch::randn({2, 4}) * 10);  // change position 3 ("the future" of 0..2)
  auto h2 = trunk->forward_sequence(y);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(torch::equal(h.select(1, i), h2.select(1, i))) << "position " << i;
  for (int i = 3; i < 6; ++i)
    EXPECT_FALSE(torch::allclose(h.select(1, i), h2.select(1, i))) << "position " << i;
}

TEST(ActorCritic, NoDropoutTrainAndEvalAgree) {
  torch::manual_seed(5);
  ActorCritic net(config(PolicyConfig::TRANSFORMER, PolicyConfig::TANH), 3, 1, V{-2}, V{2});
  auto x = torch::randn({5, 6, 3});
  auto len = torch::tensor({1L, 2L, 3L, 6L, 6L});
  net->train();
  auto a = net->forward(x, len).mean.detach();
  net->eval();
  auto b = net->forward(x, len).mean.detach();
  EXPECT_TRUE(torch::equal(a, b));
}

TEST(WeightsBlob, DetectsCorruptionTruncationAndOtherArchitectures) {
  auto cfg = config(PolicyConfig::MLP, PolicyConfig::TANH);
  const std::string blob = fishrl::policy::initial_weights_blob(cfg, 3, 1, {-2}, {2}, 1);
  EXPECT_NO_THROW(fishrl::policy::PolicyRuntime::from_blob(cfg, 3, 1, {-2}, {2}, blob));
  std::string bad = blob;
  bad[bad.size() / 2] ^= 0x20;
  EXPECT_THROW(fishrl::policy::PolicyRuntime::from_blob(cfg, 3, 1, {-2}, {2}, bad), std::runtime_error);
  EXPECT_THROW(
      fishrl::policy::PolicyRuntime::from_blob(cfg, 3, 1, {-2}, {2}, blob.substr(0, blob.size() - 1)),
      std::runtime_error);
  auto other = cfg;
  other.set_hidden(32);
  EXPECT_THROW(fishrl::policy::PolicyRuntime::from_blob(other, 3, 1, {-2}, {2}, blob), std::runtime_error);
  EXPECT_THROW(fishrl::policy::PolicyRuntime::from_blob(cfg, 3, 1, {-1}, {1}, blob), std::runtime_error);
  // Seeded: the same seed gives the same bytes, another seed other weights.
  EXPECT_EQ(blob, fishrl::policy::initial_weights_blob(cfg, 3, 1, {-2}, {2}, 1));
  EXPECT_NE(blob, fishrl::policy::initial_weights_blob(cfg, 3, 1, {-2}, {2}, 2));
}
