#include "fish_body.h"

#include "fish_geometry.h"

namespace fishrl::fish {

FishBody::FishBody(const Geometry& g, double thickness) : g_(g), body_(std::make_shared<cfd::RigidBody>()) {
  for (int k = 0; k < 3; ++k) {
    // Link k's section of the profile, its frame origin at the section's leading end (the pivot).
    const double s0 = section_start(k), s1 = section_start(k + 1);
    auto shape = std::make_shared<cfd::NacaFoil>(chord(g), thickness, s0, 0.0, 0.4, s0, s1);
    motion_[k] = std::make_shared<cfd::ProgrammedMotion>();
    body_->add(shape, motion_[k]);
  }
  set(0, State{}, Rates{});
}

void FishBody::set(double t0, const State& q, const Rates& r) {
  for (int k = 0; k < 3; ++k) {
    const P2 o = point(g_, q, k, 0.0), v = point_velocity(g_, q, r, k, 0.0);
    cfd::Pose p;
    p.origin = {o.x, o.y};
    p.angle = q.theta_rad[k];
    p.velocity = {v.x, v.y};
    p.omega = r.omega_rad[k];
    motion_[k]->set(t0, p);
  }
}

}  // namespace fishrl::fish
