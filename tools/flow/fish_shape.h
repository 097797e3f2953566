// The fish's outline for pictures and surface samples: three links posed by the kinematics (kinematics.h),
// each carrying its third of one NACA 00xx profile over L* (the solver's body, docs/fish.md), with round caps
// of the local half-thickness at the cuts, as the solver's NacaFoil sections have.
#pragma once
#include <vector>

#include "config.pb.h"
#include "fish/fish_geometry.h"
#include "fish/kinematics.h"

namespace fishrl::flow {

class FishShape {
 public:
  // The fish cfg describes (fish_geometry.h).
  explicit FishShape(const FishConfig& cfg);

  const fish::Geometry& geometry() const { return g_; }
  double centre_y() const { return g_.joint0_home.y; }
  // NACA half-thickness at s in [0, 1] along the straight body from the head tip, and its slope d/ds.
  double half_thickness(double s) const;
  double half_thickness_slope(double s) const;

  // Whether x is inside the body posed at q (any link's section or cap).
  bool inside(const fish::State& q, fish::P2 x) const;

  // A point on the surface with its outward unit normal.
  struct Station {
    int link = 0;
    double s = 0;  // body coordinate of the station, s in (0, 1)
    int side = 1;  // +1 upper (left of the link's direction), -1 lower
    fish::P2 surface, normal;
  };
  // per_side stations per side of each link, at arc positions (i + 1/2) / per_side of the link: the upper
  // side of links 1, 2, 3 then the lower side.
  std::vector<Station> stations(const fish::State& q, int per_side) const;

  // The midline at q: head tip, joint 0, joint 1, tail tip.
  std::vector<fish::P2> midline(const fish::State& q) const;

 private:
  fish::Geometry g_;
  double thickness_;
};

}  // namespace fishrl::flow
