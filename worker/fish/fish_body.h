// The fish as a BDIM body: three rigid links carrying consecutive thirds of one NACA0012 profile over the
// fish length (the tail is the foil's posterior part), each moved by user code once per control step.
#pragma once
#include <memory>

#include "cfd/body.h"
#include "kinematics.h"

namespace fishrl::fish {

class FishBody {
 public:
  // thickness: NACA 00xx thickness as a fraction of the fish length (paper: 0.12).
  explicit FishBody(const Geometry& g, double thickness = 0.12);

  // Poses every link for the control step that starts at t0: link k at its proximal point (head tip, joint 0,
  // joint 1) with angle theta_k, moving at that point's exact velocity and at omega_k, held over the step.
  void set(double t0, const State& q, const Rates& r);

  std::shared_ptr<const cfd::Body> body() const { return body_; }
  const Geometry& geometry() const { return g_; }

 private:
  Geometry g_;
  std::shared_ptr<cfd::RigidBody> body_;
  std::shared_ptr<cfd::ProgrammedMotion> motion_[3];
};

}  // namespace fishrl::fish
