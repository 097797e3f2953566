// The paper's reward: r = alpha s_I symlog(I_x / s_I) - beta s_W symlog(W / s_W) + xi_p + xi_a + xi_y + xi_e.
// One definition for the worker (which computes it) and the learner and tools (which re-derive or check it).
#pragma once
#include <array>

namespace fishrl {

// symlog(x) = sign(x) ln(1 + |x|): linear near 0, logarithmic for large |x|.
double symlog(double x);

struct RewardParams {
  double alpha = 1, beta = 1;  // preference: thrust (alpha) against input work (beta)
  double s_thrust = 1;         // s_I: impulse scale, in the simulation's units (rho U^2 L* x time)
  double s_work = 1;           // s_W: work scale
  double early_stop_penalty = -100;
};

struct RewardTerms {
  double thrust = 0;   // alpha s_I symlog(I_x / s_I)
  double work = 0;     // -beta s_W symlog(W / s_W)
  double posture = 0;  // xi_p
  double accel = 0;    // xi_a
  double lateral = 0;  // xi_y
  double early = 0;    // xi_e
  double total() const { return thrust + work + posture + accel + lateral + early; }
};

// xi_p = 75 - max(|theta1|, 20) - max(|theta2|, 20) - max(|theta3|, 35), angles in degrees: 0 inside the
// comfortable postures, negative outside.
double posture_penalty(const std::array<double, 3>& theta_deg);

// xi_a = 10 (0.15 - sum_i max(|ddtheta_i|, 0.05)), ddtheta_i the change of the step's angle increment
// (radians per control step, per step) between consecutive steps.
double accel_penalty(const std::array<double, 3>& ddtheta_rad);

// xi_y = 5 - max(|y|, 5), y the lateral position of joint 0 in the penalty's unit
// (env.fish.lateral_penalty_unit; the fish env converts).
double lateral_penalty(double y_units);

// All terms of one control step. impulse_x: thrust impulse over the step (upstream force x time);
// work: input work over the step (energy the links put into the fluid).
RewardTerms step_reward(const RewardParams& p, double impulse_x, double work,
                        const std::array<double, 3>& theta_deg, const std::array<double, 3>& ddtheta_rad,
                        double y_penalty_units, bool early_stop);

}  // namespace fishrl
