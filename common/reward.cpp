#include "reward.h"

#include <algorithm>
#include <cmath>

namespace fishrl {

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

}  // namespace fishrl
