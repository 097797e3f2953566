#include "analysis_window.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dominant_period.h"

namespace fishrl::flow {

std::optional<MotionPeriod> motion_period(const std::optional<TrigGait>& gait,
                                          const std::vector<double>& theta3, double dt) {
  if (gait && gait->omega() > 0) return MotionPeriod{2 * std::numbers::pi / gait->omega(), "gait omega"};
  const auto d = tools::dominant_period(theta3, dt);
  if (!d.found) return std::nullopt;
  return MotionPeriod{d.period, "dft theta_3"};
}

AnalysisWindow last_whole_period(std::optional<MotionPeriod> p, uint32_t steps, double dt) {
  AnalysisWindow w;
  const uint32_t n = std::max<uint32_t>(1, steps);
  uint32_t len = n;
  if (p) {
    const double want = std::max(1.0, std::round(p->period / dt));
    w.whole_period = want <= double(n);
    len = w.whole_period ? uint32_t(want) : n;
    w.period = p->period;
    w.period_source = p->source;
  } else {
    w.whole_period = false;
    w.period = n * dt;
    w.period_source = "none (whole episode)";
  }
  w.first_step = n - len;
  w.last_step = n - 1;
  w.t0 = w.first_step * dt;
  w.t1 = n * dt;
  return w;
}

std::vector<double> phase_times(const AnalysisWindow& w, int n) {
  std::vector<double> t;
  const double T = w.period;
  for (int k = 0; k < n; ++k) {
    // The first time at or after t0 whose phase is k/n.
    double tk = w.t0 + std::fmod(std::fmod(k * T / n - w.t0, T) + T, T);
    // round(T / dt) steps may fall short of T by up to dt / 2: such a phase is taken at the window's end.
    t.push_back(std::min(tk, w.t1));
  }
  std::sort(t.begin(), t.end());
  return t;
}

}  // namespace fishrl::flow
