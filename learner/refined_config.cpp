#include "refined_config.h"

#include <algorithm>

namespace fishrl {

RunConfig refined_config(const RunConfig& cfg, uint32_t factor) {
  RunConfig fine = cfg;
  FishConfig& fish = *fine.mutable_env()->mutable_fish();
  fish.set_resolution(factor * cfg.env().fish().resolution());
  if (const uint32_t m = cfg.env().fish().min_substeps(); m > 1)
    fish.set_min_substeps(std::min<uint32_t>(64, factor * m));
  return fine;
}

}  // namespace fishrl
