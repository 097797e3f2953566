// The thrust gait the fish benchmarks swim (the tests' gait): tail and trunk at 1.5 Hz (St 1.5 on L*), no
// phase offsets.
#pragma once
#include <numbers>

#include "config.pb.h"

namespace fishrl::bench {

inline TrigGait thrust_gait() {
  TrigGait g;
  for (double a : {0.0, 0.01, 0.03, 0.0}) g.add_amplitude(a);
  for (int i = 0; i < 4; ++i) g.add_phase(0);
  g.set_omega(2 * std::numbers::pi * 1.5);
  return g;
}

}  // namespace fishrl::bench
