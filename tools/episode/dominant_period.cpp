#include "dominant_period.h"

#include <array>
#include <cmath>
#include <numbers>

#include "fish/period.h"

namespace fishrl::tools {

// One estimator for the environment's St and the tools' period: fish::dominant_frequency (a least-squares
// sinusoid on a trend), here on the single channel given; the amplitude is that sinusoid's.
DominantPeriod dominant_period(const std::vector<double>& samples, double dt) {
  DominantPeriod d;
  std::vector<std::array<double, 4>> x(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) x[k] = {samples[k], 0, 0, 0};
  d.frequency = fish::dominant_frequency(x, dt);
  if (d.frequency <= 0) return d;
  d.found = true;
  d.period = 1.0 / d.frequency;
  double mean = 0;
  for (double v : samples) mean += v;
  mean /= double(samples.size());
  double re = 0, im = 0;
  const double w = 2 * std::numbers::pi * d.frequency * dt;
  for (std::size_t k = 0; k < samples.size(); ++k)
    re += (samples[k] - mean) * std::cos(w * double(k)), im += (samples[k] - mean) * std::sin(w * double(k));
  d.amplitude = 2 * std::hypot(re, im) / double(samples.size());
  return d;
}

}  // namespace fishrl::tools
