// PpoLearner through its torch-free API: learner <-> worker round trip, ratio = 1, checkpoints (and the
// policy alone from one), BC.
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "checkpoint.h"
#include "pendulum.h"
#include "policy_runtime.h"
#include "ppo_learner.h"
#include "weights_blob.h"

namespace fs = std::filesystem;
using fishrl::PolicyConfig;
using fishrl::ppo::LearnerOptions;
using fishrl::ppo::PpoLearner;
using fishrl::ppo::Trajectory;

namespace {

LearnerOptions options(PolicyConfig::Arch arch) {
  LearnerOptions o;
  o.policy.set_arch(arch);
  o.policy.set_history(8);
  o.policy.set_d_model(16);
  o.policy.set_heads(2);
  o.policy.set_layers(1);
  o.policy.set_feedforward(32);
  o.ppo.set_num_steps(256);
  o.ppo.set_num_minibatches(4);
  o.ppo.set_update_epochs(3);
  o.obs_dim = 3, o.act_dim = 1, o.low = {-2}, o.high = {2};
  o.seed = 5;
  o.total_steps = 10000;
  return o;
}

// Runs the learner's current weights on Pendulum the way a worker does: `frames` steps, whole episodes plus a
// final fragment cut mid-episode (bootstrapped from the next observation).
std::vector<Trajectory> rollout(const PpoLearner& L, const LearnerOptions& o, int frames, uint64_t seed,
                                bool deterministic = false, int max_steps = 100) {
  fishrl::Pendulum env(fishrl::PendulumConfig{}, uint32_t(max_steps));
  auto rt = fishrl::policy::PolicyRuntime::from_blob(o.policy, 3, 1, o.low, o.high, L.weights_blob());
  std::vector<Trajectory> out;
  uint64_t ep = seed * 100;
  auto obs = env.reset(ep);
  rt->reset_episode(ep);
  Trajectory t;
  t.episode_id = ep, t.weights_version = L.version();
  for (int i = 0; i < frames; ++i) {
    auto a = rt->act(obs, deterministic);
    auto sr = env.step(a.action);
    t.obs.insert(t.obs.end(), obs.begin(), obs.end());
    t.action.insert(t.action.end(), a.action.begin(), a.action.end());
    t.raw_action.insert(t.raw_action.end(), a.raw_action.begin(), a.raw_action.end());
    t.log_prob.push_back(a.log_prob);
    t.value.push_back(a.value);
    t.reward.push_back(float(sr.reward));
    obs = sr.obs;
    if (sr.truncated || i + 1 == frames) {
      t.truncated = sr.truncated;
      t.next_obs = obs;
      out.push_back(std::move(t));
      t = {};
      obs = env.reset(++ep);
      rt->reset_episode(ep);
      t.episode_id = ep, t.weights_version = L.version();
    }
  }
  return out;
}

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("fishrl_learning_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

class BothArchs : public ::testing::TestWithParam<PolicyConfig::Arch> {};

}  // namespace

TEST_P(BothArchs, WeightBlobActsOnTheWorkerAsOnTheLearner) {
  auto o = options(GetParam());
  PpoLearner L(o);
  L.update(rollout(L, o, 256, 1));                           // non-trivial weights and observation normaliser
  auto det = rollout(L, o, 150, 2, /*deterministic=*/true);  // one episode of 100, one fragment of 50
  ASSERT_EQ(det.size(), 2u);
  for (const auto& t : det) {
    std::vector<float> actions, values;
    L.evaluate(t, &actions, &values);
    ASSERT_EQ(actions.size(), t.action.size());
    for (size_t i = 0; i < actions.size(); ++i) {
      EXPECT_NEAR(actions[i], t.action[i], 1e-5) << i;
      EXPECT_NEAR(values[i], t.value[i], 1e-4 * (1 + std::abs(values[i]))) << i;
    }
  }
  // Fragments with history: the second half of an episode, with the first half as context, acts the same.
  auto& ep = det[0];
  Trajectory tail;
  const size_t cut = 60;
  tail.history.assign(ep.obs.begin(), ep.obs.begin() + cut * 3);
  tail.obs.assign(ep.obs.begin() + cut * 3, ep.obs.end());
  std::vector<float> a_tail;
  L.evaluate(tail, &a_tail, nullptr);
  for (size_t i = 0; i < a_tail.size(); ++i) EXPECT_NEAR(a_tail[i], ep.action[cut + i], 1e-5);
}

TEST_P(BothArchs, RatioIsOneOnTheFirstMinibatch) {
  auto o = options(GetParam());
  PpoLearner L(o);
  for (int round = 0; round < 3; ++round) {
    auto st = L.update(rollout(L, o, 256, 10 + round));
    EXPECT_LT(st.first_minibatch_max_abs_ratio_minus_1, 1e-4) << "round " << round;
    EXPECT_EQ(st.frames, 256u);
    EXPECT_EQ(st.version_lag_max, 0.0);
  }
  // Negative control: frames whose log-probs are not the acting policy's show up.
  auto bad = rollout(L, o, 256, 20);
  for (auto& t : bad)
    for (auto& lp : t.log_prob) lp += 0.05f;
  EXPECT_GT(L.update(std::move(bad)).first_minibatch_max_abs_ratio_minus_1, 0.04);
}

INSTANTIATE_TEST_SUITE_P(Learning, BothArchs, ::testing::Values(PolicyConfig::MLP, PolicyConfig::TRANSFORMER),
                         [](const auto& info) {
                           return info.param == PolicyConfig::MLP ? "Mlp" : "Transformer";
                         });

// A fresh critic predicts nothing of the first round's returns (explained variance near or below 0); the
// warm-up fits it first, so the first update's advantages come from a critic that explains them, and the
// actor is not touched by the warm-up (the ratio is still 1 on the first minibatch).
TEST_P(BothArchs, CriticWarmupExplainsTheFirstRound) {
  auto o = options(GetParam());
  PpoLearner cold(o);
  const auto batch = rollout(cold, o, 512, 3);
  auto cold_st = cold.update(std::vector<Trajectory>(batch));
  o.ppo.set_critic_warmup_epochs(100);
  PpoLearner warm(o);
  auto warm_st = warm.update(std::vector<Trajectory>(batch));
  // The bar: explained variance above 0 at update 1, where the cold critic's is not.
  EXPECT_LT(cold_st.explained_variance, 0.0);
  EXPECT_GT(warm_st.explained_variance, 0.0);
  EXPECT_GT(warm_st.explained_variance, cold_st.explained_variance + 0.15);
  EXPECT_GE(warm_st.critic_warmup_loss, 0.0);
  EXPECT_LT(warm_st.first_minibatch_max_abs_ratio_minus_1, 1e-4);
  // Only the first update of a run warms up.
  auto next = warm.update(rollout(warm, o, 256, 4));
  EXPECT_LT(next.critic_warmup_loss, 0.0);
}

TEST(PpoLearner, UpdateChangesWeightsAndCounters) {
  auto o = options(PolicyConfig::MLP);
  PpoLearner L(o);
  const auto before = L.flat_state();
  auto st = L.update(rollout(L, o, 300, 3));
  EXPECT_EQ(st.iteration, 1u);
  EXPECT_EQ(st.global_step, 300u);
  EXPECT_EQ(L.version(), 1u);
  EXPECT_NE(before, L.flat_state());
  EXPECT_TRUE(std::isfinite(st.policy_loss) && std::isfinite(st.value_loss) && std::isfinite(st.approx_kl));
  EXPECT_NEAR(st.learning_rate, 3e-4, 1e-12);  // first iteration: full learning rate
  EXPECT_EQ(st.epochs_run, 3);
  auto st2 = L.update(rollout(L, o, 300, 4));
  EXPECT_NEAR(st2.learning_rate, 3e-4 * (1 - 300.0 / 10000), 1e-12);
}

TEST(PpoLearner, RejectsBrokenFragments) {
  auto o = options(PolicyConfig::MLP);
  PpoLearner L(o);
  auto b = rollout(L, o, 50, 1);
  b[0].next_obs.clear();  // not terminated: a bootstrap observation is required
  EXPECT_THROW(L.update(std::move(b)), std::invalid_argument);
  EXPECT_EQ(L.version(), 0u);
}

TEST(Checkpoint, SaveLoadResumesExactly) {
  auto o = options(PolicyConfig::TRANSFORMER);
  const auto dir = temp_dir("ckpt");
  PpoLearner A(o);
  A.update(rollout(A, o, 256, 1));
  A.update(rollout(A, o, 256, 2));  // mid-episode fragments keep returns in flight in the reward scaler
  const auto saved_state = A.flat_state();
  const auto saved = A.counters();
  const std::string blob = A.weights_blob();
  const std::map<std::string, std::string> extras = {{"ledger", std::string("a\0b\xff", 4)},
                                                     {"episodes", "12"}};
  A.save_checkpoint(dir.string(), -500.0, extras, 3);
  auto next = rollout(A, o, 256, 3);
  auto next_copy = next;
  auto stA = A.update(std::move(next));

  auto o2 = o;
  o2.seed = 99;  // different initial weights and generator: everything must come from the checkpoint
  PpoLearner B(o2);
  auto got_extras = B.load_checkpoint(dir.string());
  EXPECT_EQ(got_extras, extras);
  EXPECT_EQ(B.flat_state(), saved_state);
  EXPECT_EQ(B.weights_blob(), blob);
  EXPECT_EQ(B.counters().iteration, saved.iteration);
  EXPECT_EQ(B.counters().global_step, saved.global_step);
  EXPECT_EQ(B.counters().version, saved.version);
  EXPECT_TRUE(B.counters().has_best);
  EXPECT_EQ(B.counters().best_metric, -500.0);
  auto stB = B.update(std::move(next_copy));
  EXPECT_EQ(B.flat_state(), A.flat_state());  // optimizer moments, generator, normalisers: all restored
  EXPECT_EQ(stB.policy_loss, stA.policy_loss);
  EXPECT_EQ(stB.reward_std, stA.reward_std);
  fs::remove_all(dir);
}

TEST(Checkpoint, KeepsLastKAndBestAndRefusesCorruptFiles) {
  auto o = options(PolicyConfig::MLP);
  const auto dir = temp_dir("ckpt_keep");
  PpoLearner A(o);
  const double metrics[] = {-900, -300, -600, -700, -800};
  for (double m : metrics) {
    A.update(rollout(A, o, 64, uint64_t(-m)));
    A.save_checkpoint(dir.string(), m, {}, 3);
  }
  auto files = fishrl::ppo::list_checkpoints(dir.string());
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(fs::path(files.back()).filename().string(), "ckpt_000000005.fishckpt");
  EXPECT_EQ(fs::path(files.front()).filename().string(), "ckpt_000000003.fishckpt");
  ASSERT_TRUE(fs::exists(fishrl::ppo::best_checkpoint_path(dir.string())));
  PpoLearner B(o);
  B.load_checkpoint(fishrl::ppo::best_checkpoint_path(dir.string()));
  EXPECT_EQ(B.counters().iteration, 2u);  // the -300 one
  EXPECT_EQ(B.counters().best_metric, -300);
  for (auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);

  std::string bytes = fishrl::ppo::read_file(files.back());
  bytes[bytes.size() / 3] ^= 1;
  fishrl::ppo::write_file_atomic(files.back(), bytes);
  EXPECT_THROW(B.load_checkpoint(dir.string()), std::runtime_error);
  auto t = o;
  t.policy.set_arch(PolicyConfig::TRANSFORMER);
  PpoLearner C(t);
  EXPECT_THROW(C.load_checkpoint(files.front()), std::runtime_error);  // another architecture
  EXPECT_THROW(C.load_checkpoint(temp_dir("empty").string()), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Checkpoint, ThePolicyAloneLoadsAsTheLearnerLoadsIt) {
  for (auto arch : {PolicyConfig::MLP, PolicyConfig::TRANSFORMER}) {
    SCOPED_TRACE(PolicyConfig::Arch_Name(arch));
    auto o = options(arch);
    o.ppo.set_norm_obs(true);  // a normaliser that is not the identity must come along
    const auto dir = temp_dir("ckpt_policy");
    PpoLearner A(o);
    A.update(rollout(A, o, 256, 1));
    A.update(rollout(A, o, 256, 2));
    A.save_checkpoint(dir.string());
    PpoLearner B(o);
    B.load_checkpoint(dir.string());
    const fishrl::EnvShape shape{o.obs_dim, o.act_dim, o.low, o.high};
    for (const std::string& p : {dir.string(), fishrl::ppo::latest_checkpoint(dir.string())}) {
      const auto got = fishrl::ppo::load_checkpoint_policy(p, o.policy, shape);
      EXPECT_EQ(got.blob, B.weights_blob());
      EXPECT_EQ(got.blob, A.weights_blob());
      EXPECT_EQ(got.version, B.version());
    }
    auto other = o.policy;
    other.set_arch(arch == PolicyConfig::MLP ? PolicyConfig::TRANSFORMER : PolicyConfig::MLP);
    EXPECT_THROW(fishrl::ppo::load_checkpoint_policy(dir.string(), other, shape), std::runtime_error);
    EXPECT_THROW(fishrl::ppo::load_checkpoint_policy(temp_dir("none").string(), o.policy, shape),
                 std::runtime_error);
    fs::remove_all(dir);
  }
}

TEST(BehaviourCloning, FitsALinearTargetAndSetsLogStd) {
  // Target: a = clamp(W o + b) with a known W, b, inside the box [-2, 2]^2; obs dim 3.
  for (auto arch : {PolicyConfig::MLP, PolicyConfig::TRANSFORMER}) {
    LearnerOptions o = options(arch);
    o.act_dim = 2, o.low = {-2, -2}, o.high = {2, 2};
    o.bc.set_epochs(arch == PolicyConfig::MLP ? 60 : 30);
    o.bc.set_minibatch_size(64);
    o.bc.set_learning_rate(3e-3);
    o.bc.set_heldout_fraction(0.2);
    o.bc.set_log_std_after(-1.5);
    PpoLearner L(o);
    const float W[2][3] = {{0.8f, -0.5f, 0.3f}, {-0.2f, 0.4f, 0.6f}}, b[2] = {0.1f, -0.3f};
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> U(-1, 1);
    std::vector<Trajectory> ref(40);
    for (auto& t : ref) {
      for (int i = 0; i < 50; ++i) {
        float x[3] = {U(rng) + 0.5f, U(rng), U(rng) * 0.5f};
        t.obs.insert(t.obs.end(), x, x + 3);
        for (int k = 0; k < 2; ++k)
          t.action.push_back(W[k][0] * x[0] + W[k][1] * x[1] + W[k][2] * x[2] + b[k]);
        t.reward.push_back(0);
      }
    }
    auto st = L.bc_fit(ref);
    EXPECT_EQ(st.heldout_frames, 8u * 50u);
    EXPECT_EQ(st.train_frames, 32u * 50u);
    ASSERT_EQ(st.heldout_loss.size(), st.train_loss.size());
    EXPECT_LT(st.heldout_loss.back(), 0.05 * st.heldout_loss.front()) << "arch " << arch;
    EXPECT_LT(st.heldout_loss.back(), 0.01) << "arch " << arch;
    EXPECT_NEAR(L.log_std_mean(), -1.5, 1e-6);
    EXPECT_EQ(L.version(), 1u);
    std::vector<float> a;
    L.evaluate(ref[0], &a, nullptr);  // the learner-side mean action is the fitted one
    double se = 0;
    for (size_t i = 0; i < a.size(); ++i) se += (a[i] - ref[0].action[i]) * (a[i] - ref[0].action[i]);
    EXPECT_LT(se / double(a.size()), 0.02);
  }
}

TEST(Checkpoint, RefusesAFormatOneTransformerNamingTheVersion) {
  // A format-1 checkpoint's header as the per-window transformer wrote it (the rest does not matter: the
  // format is checked first).
  torch::serialize::OutputArchive ar;
  ar.write("format", c10::IValue(int64_t(1)));
  ar.write("architecture",
           c10::IValue(std::string("transformer K=8 d_model=16 heads=2 layers=1 ff=32 shared=0")));
  std::ostringstream os;
  ar.save_to(os);
  const auto dir = temp_dir("ckpt_v1");
  fs::create_directories(dir);
  const std::string path = (dir / "ckpt_000000001.fishckpt").string();
  fishrl::ppo::write_file_atomic(path, fishrl::policy::frame_payload("FRC1", 1, os.str()));
  PpoLearner L(options(PolicyConfig::TRANSFORMER));
  try {
    L.load_checkpoint(path);
    ADD_FAILURE() << "a format-1 transformer checkpoint loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint format 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("reads format 2"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
