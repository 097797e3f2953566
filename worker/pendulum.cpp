#include "pendulum.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <thread>

namespace fishrl {

Pendulum::Pendulum(const PendulumConfig& cfg, uint32_t max_steps)
    : g_(cfg.g()), step_cost_s_(cfg.step_cost_s()), fail_reset_(cfg.fail_reset()), max_steps_(max_steps) {}

std::vector<float> Pendulum::observation() const {
  return {float(std::cos(th_)), float(std::sin(th_)), float(thdot_)};
}

std::vector<float> Pendulum::reset(uint64_t seed) {
  if (fail_reset_) throw std::runtime_error("env.pendulum.fail_reset is set: reset fails on purpose");
  // Gymnasium draws (theta, theta_dot) uniformly from [-pi, pi] x [-1, 1]; our RNG differs, the law does not.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> th(-std::numbers::pi, std::numbers::pi), thd(-1.0, 1.0);
  th_ = th(rng);
  thdot_ = thd(rng);
  t_ = 0;
  return observation();
}

StepResult Pendulum::step(std::span<const float> action) {
  if (step_cost_s_ > 0) std::this_thread::sleep_for(std::chrono::duration<double>(step_cost_s_));
  const double u = std::clamp(double(action[0]), -kMaxTorque, kMaxTorque);
  // angle_normalize(x) = ((x + pi) mod 2pi) - pi, with Python's floored modulo.
  const double two_pi = 2 * std::numbers::pi;
  double a = std::fmod(th_ + std::numbers::pi, two_pi);
  if (a < 0) a += two_pi;
  a -= std::numbers::pi;
  const double cost = a * a + 0.1 * thdot_ * thdot_ + 0.001 * u * u;

  double newthdot = thdot_ + (3 * g_ / (2 * kL) * std::sin(th_) + 3.0 / (kM * kL * kL) * u) * kDt;
  newthdot = std::clamp(newthdot, -kMaxSpeed, kMaxSpeed);
  th_ = th_ + newthdot * kDt;
  thdot_ = newthdot;
  ++t_;

  StepResult r;
  r.obs = observation();
  r.reward = -cost;
  r.reward_terms["cost"] = float(-cost);
  r.truncated = t_ >= max_steps_;
  return r;
}

}  // namespace fishrl
