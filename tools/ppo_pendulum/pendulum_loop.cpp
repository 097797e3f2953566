#include "pendulum_loop.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <numeric>

#include "pendulum.h"
#include "policy_runtime.h"
#include "ppo_learner.h"

namespace fishrl::ppo_pendulum {

double mean_last(const std::vector<double>& v, size_t n) {
  if (v.empty()) return 0;
  const size_t k = std::min(n, v.size());
  return std::accumulate(v.end() - ptrdiff_t(k), v.end(), 0.0) / double(k);
}

Result run(const Options& opt, const std::function<void(const Iteration&)>& on_iteration) {
  const auto t0 = std::chrono::steady_clock::now();
  Pendulum env(PendulumConfig{}, 200);
  const int D = env.obs_dim(), A = env.act_dim();
  ppo::LearnerOptions lo;
  lo.policy = opt.policy, lo.ppo = opt.ppo, lo.obs_dim = D, lo.act_dim = A;
  lo.low = env.action_low(), lo.high = env.action_high(), lo.seed = opt.seed,
  lo.total_steps = opt.total_steps;
  ppo::PpoLearner learner(lo);
  auto rt = policy::PolicyRuntime::from_blob(opt.policy, D, A, lo.low, lo.high, learner.weights_blob());
  const int K = rt->context();

  Result res;
  uint64_t episode = 0, env_steps = 0;
  auto start_episode = [&] {
    const uint64_t s = opt.seed * 1000003ull + episode;
    rt->reset_episode(s ^ 0x9e3779b97f4a7c15ull);
    return env.reset(s);
  };
  std::vector<float> obs = start_episode();
  uint32_t ep_step = 0;
  double ep_return = 0;
  std::deque<float> context;  // last K-1 observations of the running episode, for the next fragment's history

  while (env_steps < opt.total_steps) {
    std::vector<ppo::Trajectory> batch;
    ppo::Trajectory cur;
    auto begin = [&] {
      cur = {};
      cur.episode_id = episode, cur.first_step = ep_step, cur.weights_version = learner.version();
      cur.history.assign(context.begin(), context.end());
    };
    begin();
    const uint64_t round = std::min<uint64_t>(opt.ppo.num_steps(), opt.total_steps - env_steps);
    for (uint64_t i = 0; i < round; ++i) {
      auto a = rt->act(obs, false);
      auto sr = env.step(a.action);
      cur.obs.insert(cur.obs.end(), obs.begin(), obs.end());
      cur.action.insert(cur.action.end(), a.action.begin(), a.action.end());
      cur.raw_action.insert(cur.raw_action.end(), a.raw_action.begin(), a.raw_action.end());
      cur.log_prob.push_back(a.log_prob);
      cur.value.push_back(a.value);
      cur.reward.push_back(float(sr.reward));
      ep_return += sr.reward;
      ++ep_step, ++env_steps;
      context.insert(context.end(), obs.begin(), obs.end());
      while (int(context.size()) > (K - 1) * D) context.erase(context.begin(), context.begin() + D);
      if (sr.terminated || sr.truncated) {
        cur.terminated = sr.terminated, cur.truncated = sr.truncated, cur.next_obs = sr.obs;
        batch.push_back(std::move(cur));
        res.episode_returns.push_back(ep_return);
        ++episode, ep_step = 0, ep_return = 0;
        context.clear();
        obs = start_episode();
        if (i + 1 < round) begin();
      } else {
        obs = sr.obs;
        if (i + 1 == round) {  // the round ends mid-episode: a fragment end, bootstrap from the next obs
          cur.next_obs = obs;
          batch.push_back(std::move(cur));
        }
      }
    }
    auto st = learner.update(std::move(batch));
    rt->load(learner.weights_blob());  // the history of a running episode is kept, as on a worker
    Iteration it;
    it.global_step = env_steps, it.episodes = res.episode_returns.size();
    it.mean_return_last20 = mean_last(res.episode_returns, 20);
    it.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    it.stats = st;
    res.curve.push_back(it);
    if (on_iteration) on_iteration(it);
  }
  res.mean_return_last20 = mean_last(res.episode_returns, 20);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

Options recommended(PolicyConfig::Arch arch) {
  Options o;
  o.policy.set_arch(arch);
  o.policy.set_squash(PolicyConfig::TANH);
  o.policy.set_init_log_std(0.0);
  if (arch == PolicyConfig::TRANSFORMER) {
    o.policy.set_history(4);
    o.policy.set_d_model(32);
    o.policy.set_heads(2);
    o.policy.set_layers(1);
    o.policy.set_feedforward(64);
  }
  o.ppo.set_num_steps(1024);
  o.ppo.set_learning_rate(1e-3);
  o.ppo.set_gamma(0.95);
  o.ppo.set_gae_lambda(0.95);
  o.ppo.set_num_minibatches(16);
  o.ppo.set_update_epochs(10);
  o.ppo.set_clip_coef(0.2);
  o.ppo.set_clip_vloss(false);
  o.ppo.set_ent_coef(0.0);
  o.ppo.set_max_grad_norm(0.5);
  return o;
}

}  // namespace fishrl::ppo_pendulum
