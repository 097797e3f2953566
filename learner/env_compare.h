// What differs between two envs, compared as resolved configs (a default written out equals one left out).
#pragma once
#include <string>

#include "config.pb.h"

namespace fishrl {

// Empty when `before` and `now` are the same env; otherwise the protobuf differencer's report, one line a
// field.
std::string env_difference(const EnvConfig& before, const EnvConfig& now);

}  // namespace fishrl
