#include "dominant_period.h"

#include <cmath>
#include <numbers>

namespace fishrl::tools {

DominantPeriod dominant_period(const std::vector<double>& x, double dt) {
  DominantPeriod r;
  const std::size_t n = x.size();
  if (n < 8 || !(dt > 0)) return r;
  double mean = 0;
  for (double v : x) mean += v;
  mean /= double(n);
  // The Hann window keeps the start-up transient (the fish starts straight) and the record's ends from
  // smearing the peak; its coherent gain 1/2 is undone for the amplitude below.
  std::vector<double> w(n);
  bool flat = true;
  for (std::size_t k = 0; k < n; ++k) {
    const double hann = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * double(k) / double(n - 1));
    w[k] = (x[k] - mean) * hann;
    flat = flat && std::abs(x[k] - mean) <= 1e-14 * (1 + std::abs(mean));
  }
  if (flat) return r;
  const double record = double(n) * dt, df = 1.0 / (8 * record), nyquist = 0.5 / dt;
  double best = -1, best_f = 0;
  for (double f = 1.0 / record; f <= nyquist; f += df) {
    // e^{-i 2 pi f k dt} by repeated rotation: one complex product per sample instead of two trig calls.
    const double dphi = 2 * std::numbers::pi * f * dt, c = std::cos(dphi), s = -std::sin(dphi);
    double re = 0, im = 0, zr = 1, zi = 0;
    for (std::size_t k = 0; k < n; ++k) {
      re += w[k] * zr, im += w[k] * zi;
      const double t = zr * c - zi * s;
      zi = zr * s + zi * c, zr = t;
    }
    const double mag = std::hypot(re, im);
    if (mag > best) best = mag, best_f = f;
  }
  r.frequency = best_f;
  r.period = 1.0 / best_f;
  r.amplitude = 4 * best / double(n);  // |X| = A N / 4 for a Hann-windowed cosine of amplitude A
  r.found = true;
  return r;
}

}  // namespace fishrl::tools
