#include "fish_shape.h"

#include <algorithm>
#include <cmath>

namespace fishrl::flow {

FishShape::FishShape(const FishConfig& cfg) : g_(fish::fish_geometry(cfg)), thickness_(cfg.thickness()) {}

double FishShape::half_thickness(double s) const { return fish::half_thickness(s, thickness_); }

double FishShape::half_thickness_slope(double s) const {
  return cfd::naca_half_thickness_slope(s, thickness_);
}

bool FishShape::inside(const fish::State& q, fish::P2 x) const {
  const double L = g_.link;
  for (int k = 0; k < 3; ++k) {
    const fish::P2 b = fish::point(g_, q, k, 0.0);
    const double c = std::cos(q.theta_rad[k]), sn = std::sin(q.theta_rad[k]);
    const double dx = x.x - b.x, dy = x.y - b.y;
    const double a = dx * c + dy * sn, n = -dx * sn + dy * c;  // along and across the link
    if (a >= 0 && a <= L && std::abs(n) <= half_thickness(fish::section_start(k) + a)) return true;
    // Caps at the cuts (joints), radius = the half-thickness there, so a bent joint stays closed.
    if (k > 0 && a * a + n * n <= std::pow(half_thickness(fish::section_start(k)), 2)) return true;
    if (k < 2 && (a - L) * (a - L) + n * n <= std::pow(half_thickness(fish::section_start(k + 1)), 2))
      return true;
  }
  return false;
}

std::vector<FishShape::Station> FishShape::stations(const fish::State& q, int per_side) const {
  std::vector<Station> out;
  const double L = g_.link;
  for (int side : {1, -1})
    for (int k = 0; k < 3; ++k) {
      const double c = std::cos(q.theta_rad[k]), sn = std::sin(q.theta_rad[k]);
      for (int i = 0; i < per_side; ++i) {
        const double a = (i + 0.5) / per_side * L, s = fish::section_start(k) + a;
        const fish::P2 p = fish::point(g_, q, k, a);
        const double yt = half_thickness(s), slope = half_thickness_slope(s);
        // Surface r = p + side yt(s) n; its outward normal tilts back from n by the thickness slope.
        double nx = side * -sn - slope * c, ny = side * c - slope * sn;
        const double m = std::hypot(nx, ny);
        nx /= m, ny /= m;
        out.push_back({k, s, side, {p.x - side * yt * sn, p.y + side * yt * c}, {nx, ny}});
      }
    }
  return out;
}

std::vector<fish::P2> FishShape::midline(const fish::State& q) const {
  return {fish::head_tip(g_, q), fish::joint0(g_, q), fish::joint1(g_, q), fish::tail_tip(g_, q)};
}

}  // namespace fishrl::flow
