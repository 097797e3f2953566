#include "gait_repeats.h"

#include <array>
#include <cmath>
#include <optional>

namespace fishrl {
namespace {

// same_parameters' tolerance is at most 1e-12 + 1e-9 * 1000 (omega's bound) ~ 1e-6, far below a cell: two
// gaits that agree lie in the same cell or, per parameter, in the neighbouring one across an edge they are
// both near. Cells are centred on multiples of kCell, so round values (0, 0.01, 12.5) sit in the middle of
// theirs, and most gaits have one cell to look in.
constexpr double kCell = 1e-3;

using Cell = std::array<int64_t, 9>;

std::array<double, 9> parameters(const Gait& g) {
  return {g.amplitude[0], g.amplitude[1], g.amplitude[2], g.amplitude[3], g.omega,
          g.phase[0],     g.phase[1],     g.phase[2],     g.phase[3]};
}

uint64_t hash(const Cell& c) {
  uint64_t h = 0x9e3779b97f4a7c15ull;
  for (int64_t v : c) {  // splitmix64 steps
    h ^= uint64_t(v) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    h ^= h >> 31;
  }
  return h;
}

}  // namespace

void GaitRepeats::add(const Gait& g) {
  const auto x = parameters(g);
  Cell own;
  std::array<int64_t, 9> other{};  // the neighbour across a near edge, or own
  for (int d = 0; d < 9; ++d) {
    const double c = std::floor(x[d] / kCell + 0.5);
    own[d] = other[d] = int64_t(c);
    // A generous bound on how far a matching value can be (the relative part grows with the value).
    const double tol = 2e-12 + 2e-9 * std::abs(x[d]);
    const double lo = (c - 0.5) * kCell, hi = (c + 0.5) * kCell;
    if (x[d] - lo <= tol) other[d] = own[d] - 1;
    if (hi - x[d] <= tol) other[d] = own[d] + 1;
  }
  std::optional<uint32_t> first;
  // Every combination of own / neighbour cell over the parameters that have a neighbour (usually none).
  std::array<int, 9> near{};
  int n_near = 0;
  for (int d = 0; d < 9; ++d)
    if (other[d] != own[d]) near[n_near++] = d;
  for (uint32_t mask = 0; mask < (1u << n_near); ++mask) {
    Cell c = own;
    for (int k = 0; k < n_near; ++k)
      if ((mask >> k) & 1u) c[near[k]] = other[near[k]];
    const auto [b, e] = cells_.equal_range(hash(c));
    for (auto it = b; it != e; ++it)
      if ((!first || it->second < *first) && out_->gaits[it->second].same_parameters(g)) first = it->second;
  }
  if (first) {
    out_->repeats.emplace_back(g.index, out_->gaits[*first].index);
    return;
  }
  cells_.emplace(hash(own), uint32_t(out_->gaits.size()));
  out_->gaits.push_back(g);
}

}  // namespace fishrl
