// The gaits a search config names: a_i = A_i cos(omega t + p_i), as a deterministic list of distinct gaits in
// canonical form. The same GaitSearch always gives the same list, and a gait's index (its position in the raw
// sequence, before repeats are skipped) is its key in gaits.csv.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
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
  // The same motion written one way only (docs/gait-search.md, "Canonical form"): every phase wrapped into
  // [0, 2 pi), one within round-off of 2 pi or 0 being 0; the phase of a zero amplitude 0; with omega = 0
  // (a constant action A cos p) every phase folded onto [0, pi]. Idempotent.
  Gait canonical() const;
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
// A phase range within kFullCircleSlack of 2 pi wide (0 .. 6.2832, say) is the circle [min, min + 2 pi)
// exactly: its max is set to min + 2 pi, so grid values are exact fractions of the circle (likewise for a
// whole number of turns).
inline constexpr double kFullCircleSlack = 1e-3;
std::array<GaitAxis, 9> gait_axes(const GaitSearch& s);

// The distinct gaits of a search, in sequence order: gaits[k].index >= k, with gaps where a gait repeated
// an earlier one (same canonical parameters within Gait::same_parameters) and was skipped.
struct GaitList {
  std::vector<Gait> gaits;
  std::vector<std::pair<uint64_t, uint64_t>> repeats;  // (skipped index, index of the kept gait), in order
  uint64_t listed = 0;                                 // the raw sequence: the grid's product, or `samples`
  uint64_t duplicates() const { return listed - gaits.size(); }
  // The position in `gaits` of the gait with this index, or gaits.size() if there is none.
  size_t position(uint64_t index) const;
  // The index of the kept gait that `index` repeats, or `index` itself when it is not a skipped repeat.
  uint64_t kept_index(uint64_t index) const;
};

// GRID: mixed-radix over the axes, the last (p4) varying fastest. SOBOL/HALTON: point i of the sequence over
// the free axes only (in axis order, so the first free ones get the best-balanced dimensions), scaled to
// [min, max). Every gait is then made canonical and the repeats skipped, the first occurrence kept.
// Assumes a config that passed gait_search_rules (throws std::invalid_argument otherwise).
GaitList gait_list(const GaitSearch& s);

// How many distinct gaits the search runs (builds the list).
uint64_t gait_count(const GaitSearch& s);

}  // namespace fishrl
