// How far the fish's surface is from the domain's boundaries (free-slip walls at y = 0 and y = width, inlet
// at x = 0, outlet at x = length), in L*: the smallest gap, a lower bound from the midline and the half
// thickness.
#pragma once
#include "kinematics.h"

namespace fishrl::fish {

struct Domain {
  double length = 6, width = 3;  // L*
};

// Each link is straight, so its extreme x and y are at its end points; the surface lies at most half the
// profile's maximum thickness (thickness / 2, in L*) off the midline.
double wall_clearance(const Geometry& g, const State& q, double thickness, const Domain& d);

}  // namespace fishrl::fish
