#include "reward.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fishrl::fish {

double symlog(double x) { return std::copysign(std::log1p(std::abs(x)), x); }

// The paper's forms c - sum max(|x_i|, c_i) with c = sum c_i, written as -sum max(|x_i| - c_i, 0): the same
// function, but exactly zero inside the region instead of a round-off residue like -2.8e-16.
double posture_penalty(const std::array<double, 3>& t) {
  return -(std::max(std::abs(t[0]) - 20.0, 0.0) + std::max(std::abs(t[1]) - 20.0, 0.0) +
           std::max(std::abs(t[2]) - 35.0, 0.0));
}

double accel_penalty(const std::array<double, 3>& a) {
  double s = 0;
  for (double v : a) s += std::max(std::abs(v) - 0.05, 0.0);
  return -10.0 * s;
}

double lateral_penalty(double y) { return -std::max(std::abs(y) - 5.0, 0.0); }

RewardTerms step_reward(const RewardParams& p, double impulse_x, double work,
                        const std::array<double, 3>& theta_deg, const std::array<double, 3>& ddtheta_rad,
                        double y_penalty_units, bool early_stop) {
  RewardTerms r;
  r.thrust = p.alpha * p.s_thrust * symlog(impulse_x / p.s_thrust);
  r.work = -p.beta * p.s_work * symlog(work / p.s_work);
  r.posture = posture_penalty(theta_deg);
  r.accel = accel_penalty(ddtheta_rad);
  r.lateral = lateral_penalty(y_penalty_units);
  r.early = early_stop ? p.early_stop_penalty : 0.0;
  return r;
}

FishReward::FishReward(const FishConfig& cfg, const Geometry& g, const Domain& d)
    : cfg_(cfg), g_(g), domain_(d) {
  p_.alpha = cfg.alpha();
  p_.beta = cfg.beta();
  p_.s_thrust = cfg.s_thrust();
  p_.s_work = cfg.s_work();
}

std::string FishReward::early_stop(const StepOutcome& s, const std::array<double, 3>& th_deg) const {
  std::string why;
  if (s.flow != cfd::FlowStatus::Ok) why = std::string("flow: ") + cfd::to_string(s.flow);
  for (int i = 0; i < 3 && why.empty(); ++i)
    if (std::abs(th_deg[i]) > cfg_.theta_limit_deg())
      why = "link " + std::to_string(i + 1) + " angle beyond limit";
  for (int i = 0; i < 2 && why.empty(); ++i)
    if (std::abs(th_deg[i + 1] - th_deg[i]) > cfg_.fold_limit_deg()) why = "links folding";
  if (why.empty() && std::abs(s.q.y_links) > cfg_.y_limit()) why = "y beyond limit";
  // The free-slip walls are not open water. Measured: TPPO learned to heave at 0.9 U into the bottom wall for
  // the sideways "sail" thrust; the paper's y penalty (|y| > 5 L) lies outside the default 9 L wide domain,
  // so nothing else stops it.
  if (why.empty() && wall_clearance(g_, s.q, cfg_.thickness(), domain_) < cfg_.wall_clearance())
    why = "body within wall_clearance of the domain boundary";
  return why;
}

StepReward FishReward::step(const StepOutcome& s) const {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  std::array<double, 3> th_deg;
  for (int i = 0; i < 3; ++i) th_deg[i] = s.q.theta_rad[i] * kDeg;
  StepReward out;
  out.early_stop = early_stop(s, th_deg);
  // The paper's reward constants (75, 1000) are in its solver's grid units: impulse and work scale with the
  // square of the cells per length (force ~ rho U^2 length, time ~ length / U), independent of our grid.
  const double to_reward = cfg_.reward_length_cells() * cfg_.reward_length_cells();
  const bool pressure_only = cfg_.reward_loads() == FishConfig::PRESSURE;
  double i_reward = (pressure_only ? s.impulse_x_pressure : s.impulse_x) * to_reward;
  double w_reward = (pressure_only ? s.work_pressure : s.work) * to_reward;
  // The paper clips a step's I_x and W to its ranges ("filter out invalid information from the simulator").
  // Not an early stop: a jerky policy's added-mass impulses exceed the range while the flow is sound; a flow
  // that does fail is caught by its status (non-finite, velocity_limit).
  i_reward = std::clamp(i_reward, -kImpulseRange, kImpulseRange);
  w_reward = std::clamp(w_reward, -kWorkRange, kWorkRange);
  const double y_penalty_units = s.q.y_links * g_.link / cfg_.lateral_penalty_unit();
  out.terms =
      step_reward(p_, i_reward, w_reward, th_deg, s.ddtheta_rad, y_penalty_units, !out.early_stop.empty());
  return out;
}

}  // namespace fishrl::fish
