// Rigid motions: analytic pose and velocity as functions of time.
#include <cmath>
#include <numbers>

#include "cfd/body.h"

namespace fishrl::cfd {

Pose HarmonicMotion::pose(double t) const {
  const double w = 2 * std::numbers::pi * frequency;
  Pose p;
  p.origin = pivot0 + velocity * t + 0.5 * t * t * acceleration;
  p.origin.y += heave_amp * std::sin(w * t + heave_phase);
  p.velocity = velocity + t * acceleration;
  p.velocity.y += heave_amp * w * std::cos(w * t + heave_phase);
  p.angle = angle0 + pitch_amp * std::sin(w * t + pitch_phase);
  p.omega = pitch_amp * w * std::cos(w * t + pitch_phase);
  return p;
}

Pose ProgrammedMotion::pose(double t) const {
  Pose p = at_t0;
  const double dt = t - t0;
  p.origin += dt * at_t0.velocity;
  p.angle += dt * at_t0.omega;
  return p;
}

}  // namespace fishrl::cfd
