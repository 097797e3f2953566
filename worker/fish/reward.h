// The fish's reward, all of it: the paper's r = alpha s_I symlog(I_x / s_I) - beta s_W symlog(W / s_W) + xi_p
// + xi_a + xi_y + xi_e (appendix B), the grid-unit scaling and clipping of I_x and W, and the early stops
// that set xi_e. The fish env measures a control step (StepOutcome); FishReward turns it into the step's
// terms.
#pragma once
#include <array>
#include <string>

#include "cfd/flow.h"
#include "config.pb.h"
#include "kinematics.h"
#include "wall_clearance.h"

namespace fishrl::fish {

// symlog(x) = sign(x) ln(1 + |x|): linear near 0, logarithmic for large |x|.
double symlog(double x);

struct RewardParams {
  double alpha = 1, beta = 1;  // preference: thrust (alpha) against input work (beta)
  double s_thrust = 1;         // s_I: impulse scale, in reward units (FishReward scales the step's loads)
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
// (env.fish.lateral_penalty_unit).
double lateral_penalty(double y_units);

// All terms of one control step, in reward units. impulse_x: thrust impulse over the step (upstream force x
// time); work: input work over the step (energy the links put into the fluid).
RewardTerms step_reward(const RewardParams& p, double impulse_x, double work,
                        const std::array<double, 3>& theta_deg, const std::array<double, 3>& ddtheta_rad,
                        double y_penalty_units, bool early_stop);

// The paper's ranges of a step's thrust impulse and input work in reward units (docs/fish.md): the reward
// clips I_x and W to them. Swimming gaits stay well inside (|I| < 25, |W| < 150 here).
inline constexpr double kImpulseRange = 150, kWorkRange = 2000;

// What one control step did, as the reward sees it.
struct StepOutcome {
  cfd::FlowStatus flow = cfd::FlowStatus::Ok;
  // Over the step, in the simulation's units (L* = U = rho = 1), zero when the flow failed: thrust impulse
  // and input work of the pressure and viscous loads, and of the pressure alone.
  double impulse_x = 0, work = 0, impulse_x_pressure = 0, work_pressure = 0;
  State q;                              // the pose after the step
  std::array<double, 3> ddtheta_rad{};  // the change of each angle's increment since the previous step
};

struct StepReward {
  RewardTerms terms;
  std::string early_stop;  // why the episode ends with this step; empty if it goes on
};

// The reward env.fish asks for: alpha, beta, s_thrust, s_work, reward_length_cells, reward_loads,
// lateral_penalty_unit, and the early stops (flow status, theta_limit_deg, fold_limit_deg, y_limit,
// wall_clearance).
class FishReward {
 public:
  FishReward(const FishConfig& cfg, const Geometry& g, const Domain& d);
  StepReward step(const StepOutcome& s) const;

 private:
  std::string early_stop(const StepOutcome& s, const std::array<double, 3>& theta_deg) const;

  FishConfig cfg_;
  Geometry g_;
  Domain domain_;
  RewardParams p_;
};

}  // namespace fishrl::fish
