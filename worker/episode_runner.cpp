#include "episode_runner.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

namespace fishrl {
namespace {

void emit_error(const RunnerHooks& h, uint64_t lease_id, wire::Error::Code code, const std::string& msg) {
  wire::Envelope env;
  env.mutable_error()->set_code(code);
  env.mutable_error()->set_message(msg);
  env.mutable_error()->set_lease_id(lease_id);
  h.emit(std::move(env));
}

std::unique_ptr<ActingPolicy> make_policy(const wire::EpisodeSpec& spec, const Env& env,
                                          const RunnerHooks& h) {
  const auto& p = spec.policy();
  switch (p.kind_case()) {
    case wire::PolicySpec::kFixed:
      return make_fixed_policy(p.fixed(), env.act_dim(), env.action_low(), env.action_high());
    case wire::PolicySpec::kGait:
      return make_trig_gait(p.gait(), env.act_dim(), env.action_low(), env.action_high());
    case wire::PolicySpec::kNetwork: {
      const wire::Weights* w = h.weights ? h.weights(p.network().weights_version()) : nullptr;
      if (!w)
        throw std::runtime_error("weights version " + std::to_string(p.network().weights_version()) +
                                 " not held");
      if (!h.network) throw std::runtime_error("this worker was built without network policies");
      return h.network(*w, p.network(), env);
    }
    case wire::PolicySpec::KIND_NOT_SET:
      break;
  }
  throw std::invalid_argument("lease names no policy");
}

}  // namespace

void run_episode(const wire::Lease& lease, const RunnerHooks& h) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& spec = lease.spec();
  std::unique_ptr<Env> env;
  std::unique_ptr<ActingPolicy> policy;
  try {
    env = make_env(spec.env(), h.env_runtime);
    policy = make_policy(spec, *env, h);
  } catch (const std::exception& e) {
    spdlog::warn("lease {} (episode {}): cannot start: {}", lease.lease_id(), spec.episode_id(), e.what());
    emit_error(h, lease.lease_id(), wire::Error::BAD_LEASE, e.what());
    return;
  }
  const uint32_t chunk_frames = spec.chunk_frames() ? spec.chunk_frames() : 50;
  wire::FrameChunk chunk;
  uint32_t chunk_index = 0, step = 0;
  double ret = 0;
  bool terminated = false, truncated = false;
  std::string early_stop;
  auto flush = [&]() {
    chunk.set_lease_id(lease.lease_id());
    chunk.set_episode_id(spec.episode_id());
    chunk.set_attempt(spec.attempt());
    chunk.set_chunk_index(chunk_index++);
    wire::Envelope env_msg;
    *env_msg.mutable_chunk() = std::move(chunk);
    h.emit(std::move(env_msg));
    chunk = wire::FrameChunk();
  };
  try {
    std::vector<float> obs = env->reset(spec.seed());
    policy->reset(spec.seed());
    while (!terminated && !truncated) {
      if (h.cancel && h.cancel->load()) {
        spdlog::info("lease {} cancelled at step {}", lease.lease_id(), step);
        return;
      }
      Action a = policy->act(obs, step, step * env->control_dt());
      StepResult r = env->step(a.action);
      wire::Frame* f = chunk.add_frames();
      f->set_step(step);
      f->mutable_obs()->Add(obs.begin(), obs.end());
      f->mutable_action()->Add(a.action.begin(), a.action.end());
      f->mutable_raw_action()->Add(a.raw_action.begin(), a.raw_action.end());
      f->set_log_prob(a.log_prob);
      f->set_value(a.value);
      f->set_weights_version(policy->weights_version());
      f->set_reward(float(r.reward));
      for (auto& [k, v] : r.reward_terms) (*f->mutable_reward_terms())[k] = v;
      for (auto& [k, v] : r.info) (*f->mutable_info())[k] = v;
      f->set_terminated(r.terminated);
      f->set_truncated(r.truncated);
      ret += r.reward;
      terminated = r.terminated;
      truncated = r.truncated;
      early_stop = r.early_stop;
      if (terminated || truncated) f->mutable_next_obs()->Add(r.obs.begin(), r.obs.end());
      obs = std::move(r.obs);
      ++step;
      if (h.progress) h.progress->store(step);
      if (uint32_t(chunk.frames_size()) >= chunk_frames) flush();
    }
  } catch (const std::exception& e) {
    spdlog::error("lease {} (episode {}): environment failed at step {}: {}", lease.lease_id(),
                  spec.episode_id(), step, e.what());
    emit_error(h, lease.lease_id(), wire::Error::ENV_FAILURE, e.what());
    return;
  }
  if (chunk.frames_size() > 0) flush();
  wire::Envelope env_msg;
  auto* s = env_msg.mutable_summary();
  s->set_lease_id(lease.lease_id());
  s->set_episode_id(spec.episode_id());
  s->set_attempt(spec.attempt());
  s->set_steps(step);
  s->set_chunks(chunk_index);
  s->set_episode_return(ret);
  s->set_terminated(terminated);
  s->set_truncated(truncated);
  s->set_early_stop(early_stop);
  s->set_wall_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  for (auto& [k, v] : env->episode_metrics()) (*s->mutable_metrics())[k] = v;
  h.emit(std::move(env_msg));
}

}  // namespace fishrl
