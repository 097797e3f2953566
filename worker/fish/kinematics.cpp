#include "kinematics.h"

#include <cmath>

namespace fishrl::fish {
namespace {
P2 e(double th) { return {std::cos(th), std::sin(th)}; }
P2 eperp(double th) { return {-std::sin(th), std::cos(th)}; }  // de/dtheta
}  // namespace

P2 joint0(const Geometry& g, const State& q) {
  return {g.joint0_home.x, g.joint0_home.y + q.y_links * g.link};
}

P2 joint1(const Geometry& g, const State& q) {
  const P2 j = joint0(g, q), d = e(q.theta_rad[1]);
  return {j.x + g.link * d.x, j.y + g.link * d.y};
}

P2 head_tip(const Geometry& g, const State& q) {
  const P2 j = joint0(g, q), d = e(q.theta_rad[0]);
  return {j.x - g.link * d.x, j.y - g.link * d.y};
}

P2 tail_tip(const Geometry& g, const State& q) {
  const P2 j = joint1(g, q), d = e(q.theta_rad[2]);
  return {j.x + g.link * d.x, j.y + g.link * d.y};
}

P2 point(const Geometry& g, const State& q, int link, double a) {
  const P2 base = link == 0 ? head_tip(g, q) : link == 1 ? joint0(g, q) : joint1(g, q);
  const P2 d = e(q.theta_rad[link]);
  return {base.x + a * d.x, base.y + a * d.y};
}

P2 point_velocity(const Geometry& g, const State& q, const Rates& r, int link, double a) {
  // Joint 0 moves with ydot; the head hangs upstream of it, the tail downstream of joint 1.
  P2 v{0, r.ydot_links * g.link};
  if (link == 0) {
    // head point = joint0 - (L - a) e1
    const P2 p = eperp(q.theta_rad[0]);
    v.x -= (g.link - a) * r.omega_rad[0] * p.x;
    v.y -= (g.link - a) * r.omega_rad[0] * p.y;
  } else if (link == 1) {
    const P2 p = eperp(q.theta_rad[1]);
    v.x += a * r.omega_rad[1] * p.x;
    v.y += a * r.omega_rad[1] * p.y;
  } else {
    const P2 p1 = eperp(q.theta_rad[1]), p2 = eperp(q.theta_rad[2]);
    v.x += g.link * r.omega_rad[1] * p1.x + a * r.omega_rad[2] * p2.x;
    v.y += g.link * r.omega_rad[1] * p1.y + a * r.omega_rad[2] * p2.y;
  }
  return v;
}

}  // namespace fishrl::fish
