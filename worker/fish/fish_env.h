// The three-link fish in BDIM flow as an environment (paper: "Numerical Simulation Model", "Markov Decision
// Process Formulation", appendix B; DESIGN.md, Physics). Units: L* = 1, U = 1, rho = 1, nu = 1/Re.
#pragma once
#include <memory>

#include "cfd/flow.h"
#include "env.h"
#include "fish_body.h"
#include "reward.h"
#include "wall_clearance.h"

namespace fishrl::fish {

inline constexpr int kSensors = 13;
inline constexpr float kMaxDelta = 0.03f;  // action bound per control step (radians; L for y)

class FishEnv final : public Env {
 public:
  // runtime: the flow solver's threads (cfd::FlowParams::threads, 1..256; the same results for any count).
  FishEnv(const FishConfig& cfg, uint32_t max_steps, const EnvRuntime& runtime = {});
  int obs_dim() const override { return cfg_.pressure_sensors() ? 7 + kSensors : 7; }
  int act_dim() const override { return 4; }
  std::vector<float> action_low() const override { return std::vector<float>(4, -kMaxDelta); }
  std::vector<float> action_high() const override { return std::vector<float>(4, kMaxDelta); }
  double control_dt() const override { return cfg_.control_dt(); }
  std::vector<float> reset(uint64_t seed) override;
  StepResult step(std::span<const float> action) override;
  // C_T, C_L, C_P, eta (c = 1, L = L*: coefficient = 2 x mean) over the evaluation window: the last whole
  // periods of the motion's dominant period after `transient_periods`; st = L*/(T U) of that period;
  // window_periods (0: no whole period, the window is the whole episode), ct_episode etc. over every step,
  // ct_last_period / ct_previous_period show whether the flow has become periodic.
  std::map<std::string, double> episode_metrics() const override;
  // Where the episode's developed flow came from on the last reset: "memory", "disk", "computed", "none".
  const char* spin_up_source() const { return spin_up_source_; }

  const cfd::Flow& flow() const { return *flow_; }
  // Where the 13 pressure sensors sample now (L*): env.fish.sensor_offset outside the surface.
  std::vector<cfd::Vec2> sensor_points() const;
  const State& state() const { return q_; }
  // Last step's per-link power into the fluid, the step's mean over its CFD sub-steps: x, y and rotation
  // parts (of P = -F.v_o - M_o omega) and the solver's total (double precision).
  struct PowerSplit {
    std::array<double, 3> x{}, y{}, rot{}, total{};
  };
  const PowerSplit& last_power() const { return split_; }

 private:
  std::vector<float> observe();
  cfd::Vec2 sensor_point(int i) const;

  FishConfig cfg_;
  uint32_t max_steps_;
  EnvRuntime runtime_;
  Geometry g_;
  Domain domain_;
  std::unique_ptr<FishBody> fish_;
  std::unique_ptr<cfd::Flow> flow_;
  FishReward reward_;  // after g_ and domain_, which it is built from
  State q_;
  Rates rates_;
  std::array<double, 3> last_delta_{0, 0, 0};
  uint32_t steps_ = 0;
  // Sensors: link index, arc position from the link's proximal end, side (+1 upper, -1 lower).
  struct Sensor {
    int link;
    double a, side;
  };
  std::vector<Sensor> sensors_;
  PowerSplit split_;
  // Per step: thrust impulse, lateral impulse, work (pressure and viscous), and the pressure's thrust impulse
  // and work alone.
  struct StepRecord {
    double impulse_x, impulse_y, work, impulse_x_p, work_p;
  };
  std::vector<StepRecord> record_;
  std::vector<std::array<double, 4>> motion_;
  const char* spin_up_source_ = "none";
};

}  // namespace fishrl::fish
