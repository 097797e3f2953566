// Circle: exact signed distance d = |ξ − c| − r, normal (ξ − c)/|ξ − c|.
#include "cfd/body.h"

namespace fishrl::cfd {

double Circle::distance(Vec2 xi, Vec2& n) const {
  const Vec2 r = xi - c_;
  const double m = norm(r);
  n = m > 0 ? (1.0 / m) * r : Vec2{1, 0};
  return m - r_;
}

}  // namespace fishrl::cfd
