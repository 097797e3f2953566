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

// Hann-windowed DFT of the mean-removed samples x_n = x(n dt), evaluated on a frequency grid 8x finer than
// 1 / (N dt) from 1 / (N dt) up to Nyquist; the peak of |X(f)| is the dominant frequency. Frequencies below
// one cycle per record cannot be told apart from a trend, so they are not candidates.
DominantPeriod dominant_period(const std::vector<double>& samples, double dt);

}  // namespace fishrl::tools
