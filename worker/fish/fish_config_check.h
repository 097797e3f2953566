// The checks a fish config must pass before any flow is built: the grid (whole multiples of 8 cells for the
// multigrid), the fish inside the domain and clear of its boundaries, the sensors outside the BDIM band. The
// learner runs them at startup (no solver needed), so a bad config is refused there, not episode by episode.
#pragma once
#include <cstdint>

#include "config.pb.h"

namespace fishrl::fish {

// Throws std::invalid_argument naming the field, the value and what to change.
void check_fish_config(const FishConfig& cfg);
// Cells for a domain side of `length` L* at `resolution`; throws unless a whole multiple of 8.
int fish_grid_cells(double length, uint32_t resolution, const char* what);

}  // namespace fishrl::fish
