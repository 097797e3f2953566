#include "episode_pass.h"

namespace fishrl::flow {

EpisodeTrace run_episode_pass(tools::EpisodeSource& src, fish::FishEnv& env, const StepHook& hook) {
  EpisodeTrace tr;
  tr.control_dt = env.control_dt();
  auto obs = env.reset(src.cfg.seed());
  src.policy->reset(src.cfg.seed());
  for (uint32_t n = 0;; ++n) {
    const auto a = src.policy->act(obs, n, n * tr.control_dt);
    const StepResult r = env.step(a.action);
    StepRecord s;
    s.step = n;
    s.t = (n + 1) * tr.control_dt;
    s.q = env.state();
    s.power = env.last_power();
    // The env reports the step's work per link as a mean power (work / control_dt).
    for (int k = 0; k < 3; ++k) s.work[k] = double(r.info.at("power_" + std::to_string(k))) * tr.control_dt;
    s.thrust = r.info.at("thrust");
    s.lateral = r.info.at("lateral");
    s.reward = r.reward;
    tr.episode_return += r.reward;
    tr.steps.push_back(s);
    if (hook) hook(tr.steps.back(), env);
    obs = r.obs;
    if (r.terminated) tr.early_stop = r.early_stop;
    if (r.terminated || r.truncated) break;
  }
  tr.metrics = env.episode_metrics();
  return tr;
}

}  // namespace fishrl::flow
