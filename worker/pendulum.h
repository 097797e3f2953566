// Gymnasium Pendulum-v1, exactly (v1 integrator: clip the velocity, then integrate with it).
#pragma once
#include <random>

#include "env.h"

namespace fishrl {

class Pendulum final : public Env {
 public:
  static constexpr double kMaxSpeed = 8.0, kMaxTorque = 2.0, kDt = 0.05, kM = 1.0, kL = 1.0;
  explicit Pendulum(const PendulumConfig& cfg, uint32_t max_steps = 200);

  int obs_dim() const override { return 3; }
  int act_dim() const override { return 1; }
  std::vector<float> action_low() const override { return {float(-kMaxTorque)}; }
  std::vector<float> action_high() const override { return {float(kMaxTorque)}; }
  double control_dt() const override { return kDt; }
  std::vector<float> reset(uint64_t seed) override;
  StepResult step(std::span<const float> action) override;

  // For golden tests: start from an exact state.
  void set_state(double theta_rad, double theta_dot_rad_s) {
    th_ = theta_rad, thdot_ = theta_dot_rad_s, t_ = 0;
  }
  double theta_rad() const { return th_; }
  double theta_dot_rad_s() const { return thdot_; }
  std::vector<float> observation() const;

 private:
  double g_;
  double step_cost_s_;
  bool fail_reset_;
  uint32_t max_steps_;
  double th_ = 0, thdot_ = 0;
  uint32_t t_ = 0;
};

}  // namespace fishrl
