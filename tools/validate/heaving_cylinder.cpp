// Heaving cylinder in fluid at rest: the timing and order in Δt of the pressure load of a moving body.
#include <chrono>
#include <cmath>
#include <numbers>

#include "cases.h"

namespace fishrl::validate {
using namespace fishrl::cfd;

// At small KC the flow stays attached and the load is the potential flow's added-mass force
// F_y = −C_a ρπR² ÿ plus a small Stokes-layer force, so its phase against ÿ shows at which time inside a
// step the reported pressure belongs, and ⟨P⟩, the power put into the fluid, is only the Stokes-layer
// dissipation: an added-mass force read δ late adds C_a ρπR² ⟨ÿ²⟩ δ = ½ C_a ρπR² A² ω⁴ δ to it.
HeaveResult run_heaving_cylinder(const HeaveOptions& o) {
  HeaveResult res;
  constexpr double pi = std::numbers::pi;
  FlowParams p;
  p.threads = o.threads;
  p.cells_per_length = o.resolution;
  p.nx = p.ny = int(std::lround(o.box * o.resolution));
  p.nu = 1.0 / o.re;
  p.inflow_u = 0.0;  // closed box
  p.cfl = 10.0;      // Δt is set below, never by the CFL
  p.viscous_stress = o.viscous_stress;
  p.load_time = o.load_time;
  const double omega = 2 * pi * o.frequency, A = o.amplitude, T = 1.0 / o.frequency;
  auto body = std::make_shared<RigidBody>();
  auto motion = std::make_shared<HarmonicMotion>();
  // Off the cell centres, as in the added-mass case, so that no symmetry of the grid hides an error.
  motion->pivot0 = {0.5 * o.box + 0.3 / o.resolution, 0.5 * o.box + 0.1 / o.resolution};
  motion->frequency = o.frequency;
  motion->heave_amp = A;
  body->add(std::make_shared<Circle>(0.5), motion);
  Flow flow(p, body);
  flow.set_velocity([](Vec2) { return Vec2{0, 0}; });
  const auto t0 = std::chrono::steady_clock::now();
  const double dt = T / o.steps_per_period;
  const int n_total = int(std::lround(o.cycles * o.steps_per_period));
  const int n_fit = int(std::lround(o.fit_cycles * o.steps_per_period));
  double fs = 0, fc = 0, fs_p = 0, fc_p = 0, pw = 0, pw_p = 0;
  FlowStatus s = FlowStatus::Ok;
  for (int k = 1; k <= n_total; ++k) {
    s = flow.step(dt);
    if (s != FlowStatus::Ok) break;
    if (k <= n_total - n_fit) continue;
    const double t = k * dt;
    const PartLoads l = flow.loads(0, motion->pose(flow.loads_time()).origin);
    fs += l.force().y * std::sin(omega * t), fc += l.force().y * std::cos(omega * t);
    fs_p += l.pressure_force.y * std::sin(omega * t), fc_p += l.pressure_force.y * std::cos(omega * t);
    pw += l.power, pw_p += l.pressure_power;
  }
  const double m = pi * 0.25;  // ρπR², R = ½
  const double scale = 2.0 / n_fit / (m * A * omega * omega);
  // F = R sin(ωt − φ): sin-coefficient R cos φ, cos-coefficient −R sin φ; φ > 0 is a lag.
  res.ca = scale * std::hypot(fs_p, fc_p);
  res.lag_pressure_dt = std::atan2(-fc_p, fs_p) / omega / dt;
  res.lag_total_dt = std::atan2(-fc, fs) / omega / dt;
  const double p_ref = 0.5 * m * A * A * omega * omega * omega;  // ½ m A² ω³: the added mass's power scale
  res.power = pw / n_fit / p_ref;
  res.power_pressure = pw_p / n_fit / p_ref;
  res.steps = flow.steps();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.status = to_string(s);
  res.json.add("case", "heaving-cylinder")
      .add("resolution", o.resolution)
      .add("box", o.box)
      .add("re", o.re)
      .add("amplitude", A)
      .add("frequency", o.frequency)
      .add("kc", 2 * pi * A)
      .add("load_time", o.load_time == LoadTime::MidStep ? "mid-step" : "end")
      .add("steps_per_period", o.steps_per_period)
      .add("cfl_max", A * omega * dt * o.resolution)
      .add("ca", res.ca)
      .add("lag_pressure_dt", res.lag_pressure_dt)
      .add("lag_total_dt", res.lag_total_dt)
      .add("power_over_half_m_a2_w3", res.power)
      .add("pressure_power_over_half_m_a2_w3", res.power_pressure)
      .add("steps", res.steps)
      .add("wall_s", res.wall_s)
      .add("status", res.status);
  return res;
}

}  // namespace fishrl::validate
