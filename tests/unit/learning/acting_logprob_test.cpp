// The banded transformer: what the worker computes step by step (key/value caches) is what the learner
// computes in one pass per segment, frame by frame, to 1e-5 in the log-prob (so the PPO ratio starts at 1).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "actor_critic.h"
#include "policy_runtime.h"
#include "ppo_learner.h"

using fishrl::PolicyConfig;
using fishrl::policy::PolicyRuntime;
using fishrl::ppo::LearnerOptions;
using fishrl::ppo::PpoLearner;
using fishrl::ppo::Trajectory;

namespace {

// Two layers (the paper's depth) so that the receptive field R = 2 (K-1) + 1 exceeds the band K.
LearnerOptions options(bool shared) {
  LearnerOptions o;
  o.policy.set_arch(PolicyConfig::TRANSFORMER);
  o.policy.set_history(5);
  o.policy.set_d_model(16);
  o.policy.set_heads(2);
  o.policy.set_layers(2);
  o.policy.set_feedforward(32);
  o.policy.set_shared_trunk(shared);
  o.policy.set_init_log_std(-0.5);
  o.ppo.set_num_minibatches(4);
  o.ppo.set_update_epochs(2);
  o.ppo.set_norm_obs(true);
  o.obs_dim = 6, o.act_dim = 3, o.low = {-0.03f, -1, -2}, o.high = {0.03f, 1, 3};
  o.seed = 7;
  o.total_steps = 100000;
  return o;
}

// One episode of `T` smooth random observations acted on by a PolicyRuntime; if `swap_at` >= 0 the runtime
// loads `swap_blob` before that step (new weights mid-episode, as a worker may be sent).
Trajectory act_episode(const LearnerOptions& o, const std::string& blob, int T, uint64_t seed, int swap_at = -1,
                       const std::string& swap_blob = {}) {
  auto rt = PolicyRuntime::from_blob(o.policy, o.obs_dim, o.act_dim, o.low, o.high, blob);
  rt->reset_episode(seed);
  std::mt19937 rng{uint32_t(seed)};
  std::normal_distribution<float> n(0, 1);
  Trajectory t;
  t.episode_id = seed;
  std::vector<float> obs(size_t(o.obs_dim));
  for (int i = 0; i < T; ++i) {
    if (i == swap_at) rt->load(swap_blob);
    for (int k = 0; k < o.obs_dim; ++k) obs[size_t(k)] = 2.0f * std::sin(0.05f * float(i) * float(k + 1)) + 0.3f * n(rng);
    auto a = rt->act(obs, false);
    t.obs.insert(t.obs.end(), obs.begin(), obs.end());
    t.action.insert(t.action.end(), a.action.begin(), a.action.end());
    t.raw_action.insert(t.raw_action.end(), a.raw_action.begin(), a.raw_action.end());
    t.log_prob.push_back(a.log_prob);
    t.value.push_back(a.value);
    t.reward.push_back(0.1f * n(rng));
  }
  t.truncated = true;
  t.next_obs = obs;
  return t;
}

// Fragment [from, to) of an episode, with the R-1 observations before it as history.
Trajectory cut(const Trajectory& ep, int D, int A, int R, int from, int to) {
  Trajectory t;
  t.episode_id = ep.episode_id, t.first_step = uint32_t(from);
  auto rows = [&](const std::vector<float>& v, int w, int a, int b) {
    return std::vector<float>(v.begin() + ptrdiff_t(a) * w, v.begin() + ptrdiff_t(b) * w);
  };
  t.history = rows(ep.obs, D, std::max(0, from - (R - 1)), from);
  t.obs = rows(ep.obs, D, from, to), t.action = rows(ep.action, A, from, to);
  t.raw_action = rows(ep.raw_action, A, from, to);
  t.log_prob = rows(ep.log_prob, 1, from, to), t.value = rows(ep.value, 1, from, to);
  t.reward = rows(ep.reward, 1, from, to);
  t.truncated = to == int(ep.reward.size());
  t.next_obs = t.truncated ? ep.next_obs : rows(ep.obs, D, to, to + 1);
  return t;
}

double max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, double(std::abs(a[i] - b[i])));
  return m;
}

}  // namespace

TEST(ActingLogProb, LearnerEqualsWorkerOnEveryFrame) {
  for (bool shared : {false, true}) {
    SCOPED_TRACE(shared ? "shared trunk" : "separate trunks");
    auto o = options(shared);
    PpoLearner L(o);
    // Non-trivial weights and normaliser: one update on the runtime's own frames.
    L.update({act_episode(o, L.weights_blob(), 300, 1)});
    const std::string blob = L.weights_blob();
    const int R = 2 * (5 - 1) + 1, D = o.obs_dim, A = o.act_dim;
    auto rt = PolicyRuntime::from_blob(o.policy, D, A, o.low, o.high, blob);
    ASSERT_EQ(rt->context(), R);

    // 400 steps: longer than a segment (128 frames) and than R, so caches wrap and segments need context.
    auto ep = act_episode(o, blob, 400, 2);
    const double whole = max_abs_diff(L.log_probs({ep}), ep.log_prob);
    EXPECT_LT(whole, 1e-5);
    // The same episode as fragments cut mid-episode (history = the R-1 observations before each).
    std::vector<Trajectory> frags = {cut(ep, D, A, R, 0, 37), cut(ep, D, A, R, 37, 41), cut(ep, D, A, R, 41, 300),
                                     cut(ep, D, A, R, 300, 400)};
    std::vector<float> got, want;
    for (auto& f : frags) want.insert(want.end(), f.log_prob.begin(), f.log_prob.end());
    got = L.log_probs(frags);
    EXPECT_LT(max_abs_diff(got, want), 1e-5);
    // Guard against a trivial pass: a history one observation short of R-1 moves the first frame's log-prob
    // by more than the tolerance (the two stacked bands reach R-1 = 8 observations back, not K-1 = 4).
    auto short_hist = frags[2];
    short_hist.history.erase(short_hist.history.begin(), short_hist.history.begin() + D);
    EXPECT_GT(std::abs(L.log_probs({short_hist})[0] - short_hist.log_prob[0]), 2e-5);
    // So the PPO ratio of the first minibatch is 1.
    EXPECT_LT(L.update(std::move(frags)).first_minibatch_max_abs_ratio_minus_1, 1e-4);
    std::printf("max |log-prob learner - worker| over 400 frames: %.3g (whole episode)\n", whole);
  }
}

TEST(ActingLogProb, NewWeightsMidEpisodeActAsIfTheyHadSeenTheWholeEpisode) {
  auto o = options(false);
  PpoLearner L(o);
  const std::string old_blob = L.weights_blob();
  L.update({act_episode(o, old_blob, 300, 3)});
  const std::string new_blob = L.weights_blob();
  // Acting with the old weights for 150 steps, then the new ones: from step 150 on, the log-probs are those
  // of the new weights over the whole episode (the caches are rebuilt from the observations).
  auto ep = act_episode(o, old_blob, 260, 4, 150, new_blob);
  const int R = 9;
  auto tail = cut(ep, o.obs_dim, o.act_dim, R, 150, 260);
  EXPECT_LT(max_abs_diff(L.log_probs({tail}), tail.log_prob), 1e-5);
}
