#include "network_policy.h"

#include <google/protobuf/text_format.h>

#include <stdexcept>

#include "policy_runtime.h"

namespace fishrl {
namespace {

class NetworkActor final : public ActingPolicy {
 public:
  NetworkActor(std::unique_ptr<policy::PolicyRuntime> rt, uint64_t version, bool deterministic)
      : rt_(std::move(rt)), version_(version), deterministic_(deterministic) {}
  void reset(uint64_t seed) override { rt_->reset_episode(seed); }
  Action act(std::span<const float> obs, uint32_t, double) override {
    auto a = rt_->act(obs, deterministic_);
    return Action{std::move(a.action), std::move(a.raw_action), a.log_prob, a.value};
  }
  uint64_t weights_version() const override { return version_; }

 private:
  std::unique_ptr<policy::PolicyRuntime> rt_;
  uint64_t version_;
  bool deterministic_;
};

}  // namespace

NetworkPolicyFactory network_policy_factory() {
  return [](const wire::Weights& w, const wire::NetworkPolicy& spec,
            const Env& env) -> std::unique_ptr<ActingPolicy> {
    // The learner names the architecture as a PolicyConfig in text format; the blob loads into it.
    PolicyConfig cfg;
    if (!google::protobuf::TextFormat::ParseFromString(w.architecture(), &cfg))
      throw std::runtime_error("weights version " + std::to_string(w.version()) +
                               " carry an architecture this worker cannot read (version mismatch?)");
    auto rt = policy::PolicyRuntime::from_blob(cfg, env.obs_dim(), env.act_dim(), env.action_low(),
                                               env.action_high(), w.blob());
    return std::make_unique<NetworkActor>(std::move(rt), w.version(), spec.deterministic());
  };
}

void init_worker_threads() { policy::set_torch_threads(1, 1); }

}  // namespace fishrl
