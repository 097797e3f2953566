#include "acting_policy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fishrl {
namespace {

float at(const google::protobuf::RepeatedField<float>& v, int i, float dflt) {
  if (v.empty()) return dflt;
  return v.size() == 1 ? v[0] : v[i];
}

class Fixed final : public ActingPolicy {
 public:
  Fixed(const FixedPolicy& p, int act_dim, std::vector<float> low, std::vector<float> high)
      : p_(p), act_dim_(act_dim), low_(std::move(low)), high_(std::move(high)) {
    for (auto* f : {&p.gain(), &p.bias()})
      if (f->size() > 1 && f->size() != act_dim)
        throw std::invalid_argument("fixed_policy gain/bias has " + std::to_string(f->size()) +
                                    " entries; give 1 or act_dim = " + std::to_string(act_dim));
  }
  void reset(uint64_t seed) override { rng_.seed(seed ^ 0x9e3779b97f4a7c15ull); }
  Action act(std::span<const float> obs, uint32_t, double) override {
    Action a;
    std::normal_distribution<float> n(0.f, 1.f);
    for (int i = 0; i < act_dim_; ++i) {
      float v = at(p_.gain(), i, 0.f) * obs[i % obs.size()] + at(p_.bias(), i, 0.f);
      if (p_.noise_std() > 0) v += p_.noise_std() * n(rng_);
      a.action.push_back(std::clamp(v, low_[i], high_[i]));
    }
    a.raw_action = a.action;
    return a;
  }

 private:
  FixedPolicy p_;
  int act_dim_;
  std::vector<float> low_, high_;
  std::mt19937_64 rng_;
};

class Trig final : public ActingPolicy {
 public:
  Trig(const TrigGait& g, int act_dim, std::vector<float> low, std::vector<float> high)
      : g_(g), act_dim_(act_dim), low_(std::move(low)), high_(std::move(high)) {
    if (g.amplitude_size() != act_dim || (g.phase_size() != act_dim && g.phase_size() != 0))
      throw std::invalid_argument("trig gait needs " + std::to_string(act_dim) +
                                  " amplitudes and phases, got " + std::to_string(g.amplitude_size()) +
                                  " and " + std::to_string(g.phase_size()));
  }
  void reset(uint64_t) override {}
  Action act(std::span<const float>, uint32_t, double t) override {
    Action a;
    for (int i = 0; i < act_dim_; ++i) {
      const double p = g_.phase_size() ? g_.phase(i) : 0.0;
      a.action.push_back(
          std::clamp(float(g_.amplitude(i) * std::cos(g_.omega() * t + p)), low_[i], high_[i]));
    }
    a.raw_action = a.action;
    return a;
  }

 private:
  TrigGait g_;
  int act_dim_;
  std::vector<float> low_, high_;
};

}  // namespace

std::unique_ptr<ActingPolicy> make_fixed_policy(const FixedPolicy& p, int act_dim, std::vector<float> low,
                                                std::vector<float> high) {
  return std::make_unique<Fixed>(p, act_dim, std::move(low), std::move(high));
}

std::unique_ptr<ActingPolicy> make_trig_gait(const TrigGait& g, int act_dim, std::vector<float> low,
                                             std::vector<float> high) {
  return std::make_unique<Trig>(g, act_dim, std::move(low), std::move(high));
}

}  // namespace fishrl
