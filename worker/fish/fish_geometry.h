// The fish's layout in one place: three links of L = L*/3 carrying consecutive thirds of one NACA 00xx
// profile over the fish length L* = 3 L (the tail is the foil's posterior part), joint 0 on the domain's
// centre line.
#pragma once
#include "cfd/naca.h"
#include "config.pb.h"
#include "kinematics.h"

namespace fishrl::fish {

// The fish a FishConfig describes: link L = L*/3, joint 0 at (joint0_x, domain_width / 2) when y = 0.
Geometry fish_geometry(const FishConfig& cfg);
// The same fish with joint 0 at joint0_home when y = 0 (a domain of the caller's own).
Geometry fish_geometry(P2 joint0_home);

// The profile's chord: the whole fish, 3 L.
inline double chord(const Geometry& g) { return 3 * g.link; }

// Body coordinate s (chord fraction from the head tip, 0..1) where link k's third of the profile starts:
// link k holds [section_start(k), section_start(k + 1)].
inline double section_start(int k) { return k / 3.0; }

// The profile's half-thickness in L* at body coordinate s, thickness a fraction of L* (env.fish.thickness).
inline double half_thickness(double s, double thickness) { return cfd::naca_half_thickness(s, thickness); }

}  // namespace fishrl::fish
