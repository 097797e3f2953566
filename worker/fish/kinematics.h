// Three-link fish kinematics (DESIGN.md, Physics): joint positions and the exact velocity of every body point
// from q = (theta1, theta2, theta3, y) and its rate. Lengths in L* (fish length = 1, link length L = 1/3),
// angles in radians from the +x axis (the flow direction), y of joint 0 in link lengths L.
#pragma once
#include <array>

namespace fishrl::fish {

struct P2 {
  double x = 0, y = 0;
};

struct State {
  std::array<double, 3> theta_rad{0, 0, 0};
  double y_links = 0;
};

struct Rates {
  std::array<double, 3> omega_rad{0, 0, 0};  // dtheta_i/dt
  double ydot_links = 0;                     // dy/dt in L per time unit
};

struct Geometry {
  double link = 1.0 / 3.0;  // L = L*/3; fish_geometry.h places the fish in a domain
  P2 joint0_home{0, 0};     // joint 0 at y = 0 (x is fixed)
};

// Link i (0 head, 1 trunk, 2 tail) runs from its proximal end to its distal end along e_i:
//   head: joint0 - L e1 -> joint0; trunk: joint0 -> joint1 = joint0 + L e2; tail: joint1 -> joint1 + L e3.
P2 joint0(const Geometry& g, const State& q);
P2 joint1(const Geometry& g, const State& q);
P2 head_tip(const Geometry& g, const State& q);
P2 tail_tip(const Geometry& g, const State& q);

// The point at arc length a in [0, L] from the head tip (link 0), joint 0 (link 1) or joint 1 (link 2).
P2 point(const Geometry& g, const State& q, int link, double a);

// Velocity of that material point: rigid-link kinematics, d/dt of point(), in closed form.
P2 point_velocity(const Geometry& g, const State& q, const Rates& r, int link, double a);

}  // namespace fishrl::fish
