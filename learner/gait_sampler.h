// The gaits a search config names: a_i = A_i cos(omega t + p_i), as a deterministic list. The same
// GaitSearch always gives the same list, and a gait's index (its position) is its key in gaits.csv.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "config.pb.h"

namespace fishrl {

struct Gait {
  uint64_t index = 0;
  std::array<double, 4> amplitude{};  // head, trunk, tail (radians per step), y (L per step)
  double omega = 0;                   // radians per L*/U
  std::array<double, 4> phase{};      // radians
  TrigGait to_proto() const;
  // Same parameters within round-off of a CSV round trip (relative 1e-9, absolute 1e-12).
  bool same_parameters(const Gait& o) const;
  std::string describe() const;  // "A=(..) omega=.. p=(..)"
};

// The 9 axes in the order the sampler uses them: A1..A4, omega, p1..p4. Phases not given are fixed at 0.
struct GaitAxis {
  std::string name;  // "A1", "omega", "p3", ...
  double min = 0, max = 0;
  uint32_t points = 1;    // GRID only
  bool periodic = false;  // a phase axis spanning a whole circle: max is min again, so the grid leaves it out
  bool fixed() const { return min == max; }
  double grid_value(uint32_t k) const;  // k in [0, points)
};
std::array<GaitAxis, 9> gait_axes(const GaitSearch& s);

// How many gaits the search lists: the product of the grid's points, or `samples`.
uint64_t gait_count(const GaitSearch& s);

// GRID: mixed-radix over the axes, the last (p4) varying fastest. SOBOL/HALTON: point i of the sequence over
// the free axes only (in axis order, so the first free ones get the best-balanced dimensions), scaled to
// [min, max). Assumes a config that passed gait_search_rules (throws std::invalid_argument otherwise).
std::vector<Gait> gait_list(const GaitSearch& s);

}  // namespace fishrl
