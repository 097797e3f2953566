// The training config on a grid refined by a whole factor, for the pipeline's refinement check.
#pragma once
#include <cstdint>

#include "config.pb.h"

namespace fishrl {

/// refined_config(cfg, factor): cfg with env.fish.resolution x factor. A floor on the sub-steps
/// (env.fish.min_substeps > 1) is multiplied too, capped at its maximum 64, so that the check halves the time
/// step with the cell size, as the CFL limit does on its own.
RunConfig refined_config(const RunConfig& cfg, uint32_t factor);

}  // namespace fishrl
