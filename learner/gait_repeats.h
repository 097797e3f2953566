// Skipping the gaits of a list that repeat an earlier one (docs/gait-search.md: a gait is never run twice).
// Two gaits repeat when their canonical parameters agree within Gait::same_parameters, the tolerance a
// gaits.csv row is matched with on resume; found in constant expected time, so a 10^6-gait grid is cheap.
#pragma once
#include <cstdint>
#include <unordered_map>

#include "gait_sampler.h"

namespace fishrl {

class GaitRepeats {
 public:
  explicit GaitRepeats(GaitList* out) : out_(out) {}
  // Appends a canonical gait to out->gaits, or, when it repeats one kept before, records it in out->repeats
  // with the first such gait. Gaits come in sequence order (index ascending).
  void add(const Gait& g);

 private:
  GaitList* out_;
  // Parameters binned into cells far wider than the tolerance: hash of a cell -> positions in out_->gaits.
  std::unordered_multimap<uint64_t, uint32_t> cells_;
};

}  // namespace fishrl
