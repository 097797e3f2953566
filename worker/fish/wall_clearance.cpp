#include "wall_clearance.h"

#include <algorithm>

namespace fishrl::fish {

double wall_clearance(const Geometry& g, const State& q, double thickness, const Domain& d) {
  const P2 pts[4] = {head_tip(g, q), joint0(g, q), joint1(g, q), tail_tip(g, q)};
  double gap = std::min(d.length, d.width);
  for (const P2& p : pts) gap = std::min({gap, p.x, d.length - p.x, p.y, d.width - p.y});
  return gap - thickness / 2;
}

}  // namespace fishrl::fish
