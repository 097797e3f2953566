#include "policy_runtime.h"

#include <c10/core/InferenceMode.h>
#include <dlfcn.h>

#include <atomic>
#include <random>
#include <stdexcept>

#include "actor_critic.h"

namespace fishrl::policy {

struct PolicyRuntime::Impl {
  ActorCritic net;
  int K, D, A;
  // Last K observations (K = context(): the receptive field), oldest first, left-aligned: rows 0..len-1.
  // The MLP reads the newest; the transformer acts from its key/value caches and keeps the ring to rebuild
  // them when new weights arrive mid-episode.
  std::vector<float> ring;
  int64_t len = 0;
  KvCache actor_cache, critic_cache;
  std::mt19937_64 rng{0};
  std::normal_distribution<float> normal{0.f, 1.f};
  Impl(ActorCritic n)
      : net(std::move(n)), K(net->context()), D(net->obs_dim()), A(net->act_dim()), ring(size_t(K) * D) {}
};

PolicyRuntime::PolicyRuntime(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PolicyRuntime::~PolicyRuntime() = default;

std::unique_ptr<PolicyRuntime> PolicyRuntime::from_blob(const PolicyConfig& cfg, int obs_dim, int act_dim,
                                                        std::vector<float> act_low,
                                                        std::vector<float> act_high,
                                                        const std::string& blob) {
  ActorCritic net(nullptr);
  try {
    net = ActorCritic(cfg, obs_dim, act_dim, std::move(act_low), std::move(act_high));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("policy config: ") + e.what());
  }
  net->load_blob(blob);
  net->eval();
  auto rt = std::unique_ptr<PolicyRuntime>(new PolicyRuntime(std::make_unique<Impl>(std::move(net))));
  rt->reset_episode(0);
  return rt;
}

void PolicyRuntime::load(const std::string& blob) {
  auto& m = *impl_;
  m.net->load_blob(blob);
  if (!m.net->transformer() || m.len == 0) return;
  // The caches hold the old weights' keys and values: recompute them from the observations seen so far,
  // which cover everything the next outputs depend on.
  c10::InferenceMode guard;
  m.net->prime(torch::from_blob(m.ring.data(), {1, m.len, m.D}, torch::kFloat), m.actor_cache,
               m.critic_cache);
}

void PolicyRuntime::reset_episode(uint64_t seed) {
  impl_->len = 0;
  impl_->actor_cache = {}, impl_->critic_cache = {};
  std::fill(impl_->ring.begin(), impl_->ring.end(), 0.f);
  impl_->rng.seed(seed);
  impl_->normal.reset();
}

int PolicyRuntime::context() const { return impl_->K; }
const std::string& PolicyRuntime::architecture() const { return impl_->net->architecture(); }

PolicyRuntime::Act PolicyRuntime::act(std::span<const float> obs, bool deterministic) {
  auto& m = *impl_;
  if (int(obs.size()) != m.D)
    throw std::invalid_argument("PolicyRuntime::act: observation has " + std::to_string(obs.size()) +
                                " numbers, the policy expects " + std::to_string(m.D));
  if (m.len == m.K) {  // full: drop the oldest
    std::copy(m.ring.begin() + m.D, m.ring.end(), m.ring.begin());
    m.len = m.K - 1;
  }
  std::copy(obs.begin(), obs.end(), m.ring.begin() + m.len * m.D);
  ++m.len;

  c10::InferenceMode guard;
  PolicyOut out;
  if (m.net->transformer()) {
    out = m.net->step(torch::from_blob(const_cast<float*>(obs.data()), {m.D}, torch::kFloat), m.actor_cache,
                      m.critic_cache);
  } else {
    auto x = torch::from_blob(m.ring.data(), {1, m.K, m.D}, torch::kFloat);
    out = m.net->forward(x, torch::full({1}, m.len, torch::kLong));
  }
  auto mean = out.mean.contiguous();
  auto sigma = m.net->std().contiguous();
  Act a;
  a.raw_action.resize(m.A);
  const float* mu = mean.data_ptr<float>();
  const float* sd = sigma.data_ptr<float>();
  for (int i = 0; i < m.A; ++i) a.raw_action[i] = deterministic ? mu[i] : mu[i] + sd[i] * m.normal(m.rng);
  auto u = torch::from_blob(a.raw_action.data(), {1, m.A}, torch::kFloat);
  auto act = m.net->squash(u).contiguous();
  a.action.assign(act.data_ptr<float>(), act.data_ptr<float>() + m.A);
  a.log_prob = m.net->log_prob(mean, u).item<float>();
  a.value = out.value.item<float>();
  return a;
}

std::string initial_weights_blob(const PolicyConfig& cfg, int obs_dim, int act_dim,
                                 const std::vector<float>& low, const std::vector<float>& high,
                                 uint64_t seed) {
  torch::manual_seed(seed);
  ActorCritic net(cfg, obs_dim, act_dim, low, high);
  return net->to_blob();
}

void set_torch_threads(int intra_op, int inter_op) {
  // LibTorch here uses the system BLAS (Debian: an alternative, OpenBLAS when installed), which keeps its own
  // thread pool; OPENBLAS_NUM_THREADS is read when the library loads, so set it through the API if it is
  // there.
  if (intra_op > 0)
    if (auto* f = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
      f(intra_op);
  static std::atomic<bool> interop_done{false};
  if (intra_op > 0) torch::set_num_threads(intra_op);
  if (inter_op > 0 && !interop_done.exchange(true)) torch::set_num_interop_threads(inter_op);
}

}  // namespace fishrl::policy
