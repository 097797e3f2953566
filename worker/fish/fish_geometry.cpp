#include "fish_geometry.h"

namespace fishrl::fish {

Geometry fish_geometry(const FishConfig& cfg) {
  return fish_geometry({cfg.joint0_x(), cfg.domain_width() / 2});
}

Geometry fish_geometry(P2 joint0_home) {
  Geometry g;  // link: Geometry's L = L*/3
  g.joint0_home = joint0_home;
  return g;
}

}  // namespace fishrl::fish
