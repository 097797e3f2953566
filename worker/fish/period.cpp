#include "period.h"

#include <cmath>
#include <numbers>

namespace fishrl::fish {
namespace {

// The variance of x (already free of its mean and line) explained by a least-squares sinusoid at f, with the
// sinusoid's own mean and line projected out too: exact for a pure tone on a trend (no leakage bias), unlike
// the plain periodogram, which is off by a fraction of a bin for records of a few periods.
double power_at(const std::vector<std::array<double, 4>>& x, double dt, double f, double tm, double stt) {
  // e^{i w n} by rotation (one sin/cos per frequency, not per sample; double keeps the drift ~1e-12).
  const double w = 2 * std::numbers::pi * f * dt, cw = std::cos(w), sw = std::sin(w);
  std::array<double, 4> xc{}, xs{};
  double sc = 0, ss = 0, tc = 0, ts = 0, cc = 0, cs = 0, s2 = 0;
  double cr = 1, ci = 0;
  const double n = double(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    for (int c = 0; c < 4; ++c) xc[c] += x[k][c] * cr, xs[c] += x[k][c] * ci;
    const double t = double(k) - tm;
    sc += cr, ss += ci, tc += t * cr, ts += t * ci, cc += cr * cr, cs += cr * ci, s2 += ci * ci;
    const double nr = cr * cw - ci * sw;
    ci = ci * cw + cr * sw;
    cr = nr;
  }
  const double g11 = cc - sc * sc / n - tc * tc / stt, g22 = s2 - ss * ss / n - ts * ts / stt;
  const double g12 = cs - sc * ss / n - tc * ts / stt, det = g11 * g22 - g12 * g12;
  if (!(det > 1e-12 * (g11 + g22) * (g11 + g22))) return 0;
  double p = 0;
  for (int c = 0; c < 4; ++c)
    p += (g22 * xc[c] * xc[c] - 2 * g12 * xc[c] * xs[c] + g11 * xs[c] * xs[c]) / det;
  return p;
}

}  // namespace

double dominant_frequency(const std::vector<std::array<double, 4>>& series, double dt) {
  const std::size_t n = series.size();
  if (n < 8 || dt <= 0) return 0;
  std::vector<std::array<double, 4>> x(series);
  double var = 0;
  const double tm = 0.5 * double(n - 1);
  double stt = 0;
  for (std::size_t k = 0; k < n; ++k) stt += (k - tm) * (k - tm);
  for (int c = 0; c < 4; ++c) {
    double mean = 0, sxt = 0;
    for (std::size_t k = 0; k < n; ++k) mean += x[k][c];
    mean /= double(n);
    for (std::size_t k = 0; k < n; ++k) sxt += (x[k][c] - mean) * (k - tm);
    const double slope = sxt / stt;
    for (std::size_t k = 0; k < n; ++k) {
      x[k][c] -= mean + slope * (k - tm);
      var += x[k][c] * x[k][c];
    }
  }
  if (var < 1e-20 * double(n)) return 0;
  const double df = 1.0 / (double(n) * dt), f_nyq = 0.5 / dt;
  double best_f = df, best_p = -1;
  for (double f = df; f <= f_nyq; f += 0.25 * df) {
    const double p = power_at(x, dt, f, tm, stt);
    if (p > best_p) best_p = p, best_f = f;
  }
  // Golden-section search for the peak within a quarter bin either side.
  double a = std::max(0.5 * df, best_f - 0.25 * df), b = std::min(f_nyq, best_f + 0.25 * df);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c1 = b - g * (b - a), c2 = a + g * (b - a);
  double p1 = power_at(x, dt, c1, tm, stt), p2 = power_at(x, dt, c2, tm, stt);
  for (int it = 0; it < 40; ++it) {
    if (p1 > p2)
      b = c2, c2 = c1, p2 = p1, c1 = b - g * (b - a), p1 = power_at(x, dt, c1, tm, stt);
    else
      a = c1, c1 = c2, p1 = p2, c2 = a + g * (b - a), p2 = power_at(x, dt, c2, tm, stt);
  }
  return 0.5 * (a + b);
}

Window whole_period_window(std::size_t n_steps, double dt, double frequency, int transient_periods) {
  if (frequency <= 0 || n_steps == 0) return {};
  const double period = 1.0 / frequency, total = double(n_steps) * dt;
  const int whole = int(std::floor(total / period + 1e-9));
  const int periods = whole - transient_periods;
  if (periods < 1) return {};
  // The window is rounded to whole control steps (an error of at most half a step in its length).
  const auto steps = std::size_t(std::lround(periods * period / dt));
  return {n_steps - std::min(steps, n_steps), periods};
}

}  // namespace fishrl::fish
