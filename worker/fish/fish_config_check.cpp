#include "fish_config_check.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fish_geometry.h"
#include "wall_clearance.h"

namespace fishrl::fish {

int fish_grid_cells(double length, uint32_t resolution, const char* what) {
  const double n = length * resolution;
  const int ni = int(std::lround(n));
  if (std::abs(n - ni) > 1e-9 || ni % 8 != 0)
    throw std::invalid_argument(std::string("env.fish: ") + what + " x resolution = " + std::to_string(n) +
                                " cells must be a whole multiple of 8 (multigrid needs 4 levels)");
  return ni;
}

void check_fish_config(const FishConfig& cfg) {
  fish_grid_cells(cfg.domain_length(), cfg.resolution(), "domain_length");
  fish_grid_cells(cfg.domain_width(), cfg.resolution(), "domain_width");
  const Geometry g = fish_geometry(cfg);
  const Domain domain{cfg.domain_length(), cfg.domain_width()};
  if (cfg.joint0_x() - g.link < 0.1 || cfg.joint0_x() + 2 * g.link > cfg.domain_length() - 0.1)
    throw std::invalid_argument("env.fish.joint0_x: the fish must lie inside the domain");
  if (const double c = wall_clearance(g, State{}, cfg.thickness(), domain); c < cfg.wall_clearance())
    throw std::invalid_argument(
        "env.fish.wall_clearance " + std::to_string(cfg.wall_clearance()) +
        " L*: the straight fish is only " + std::to_string(c) +
        " L* from a domain boundary; enlarge env.fish.domain_width / domain_length, move "
        "joint0_x, or lower wall_clearance");
  // A sensor inside the BDIM band (eps cells each side of the surface, one more for the bilinear stencil)
  // reads the blended, not the fluid's, pressure.
  if (cfg.pressure_sensors() && cfg.sensor_offset() * cfg.resolution() < cfg.eps() + 1 - 1e-9)
    throw std::invalid_argument("env.fish.sensor_offset " + std::to_string(cfg.sensor_offset()) + " L* is " +
                                std::to_string(cfg.sensor_offset() * cfg.resolution()) +
                                " cells at resolution " + std::to_string(cfg.resolution()) +
                                ", inside the BDIM band (eps + 1 = " + std::to_string(cfg.eps() + 1) +
                                " cells): raise sensor_offset to at least " +
                                std::to_string((cfg.eps() + 1) / cfg.resolution()) + " or the resolution");
}

}  // namespace fishrl::fish
