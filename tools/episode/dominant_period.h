// The dominant period of a sampled motion (paper: "all the results still present periodicity ... we intercept
// time periods ... to evaluate the St"): for a network policy there is no omega, so the period is read off
// the angle series itself.
#pragma once
#include <vector>

namespace fishrl::tools {

struct DominantPeriod {
  double frequency = 0;  // cycles per time unit (St = L* f / U = f in the fish's units)
  double period = 0;     // 1 / frequency
  double amplitude = 0;  // of that component (same units as the samples)
  bool found = false;    // false for a constant (or too short) series
};

// The frequency of fish::dominant_frequency (worker/fish/period.h) on this one series, the period, and the
// amplitude of that component; found = false for a constant, drifting or too short series.
DominantPeriod dominant_period(const std::vector<double>& samples, double dt);

}  // namespace fishrl::tools
