#include "gait_sampler.h"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "gait_repeats.h"
#include "gait_search_rules.h"
#include "low_discrepancy.h"

namespace fishrl {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

bool close(double a, double b) {
  return std::abs(a - b) <= 1e-12 + 1e-9 * std::max(std::abs(a), std::abs(b));
}

// Into [0, 2 pi). fmod is exact, so a phase already in range keeps its bits (grid values stay exact); a
// negative one is shifted by one rounding. Within round-off of either end it is 0 (never -0, never 2 pi - 1
// ulp), so 2 pi - 1e-15, -1e-15 and 0 are one key.
double wrap_phase(double p) {
  double w = std::fmod(p, kTwoPi);
  if (w < 0) w += kTwoPi;
  return close(w, kTwoPi) || close(w, 0) ? 0.0 : w;
}

template <class R>
GaitAxis axis(std::string name, const R& r) {
  GaitAxis a;
  a.name = std::move(name);
  a.min = r.min();
  a.max = r.max();
  a.points = r.points();
  return a;
}

void set(Gait& g, int axis, double v) {
  if (axis < 4)
    g.amplitude[axis] = v;
  else if (axis == 4)
    g.omega = v;
  else
    g.phase[axis - 5] = v;
}

uint64_t sequence_length(const GaitSearch& s, const std::array<GaitAxis, 9>& ax) {
  if (s.method() != GaitSearch::GRID) return s.samples();
  uint64_t n = 1;
  for (const auto& a : ax) n *= a.fixed() ? 1 : a.points;
  return n;
}

}  // namespace

TrigGait Gait::to_proto() const {
  TrigGait t;
  for (double a : amplitude) t.add_amplitude(a);
  t.set_omega(omega);
  for (double p : phase) t.add_phase(p);
  return t;
}

bool Gait::same_parameters(const Gait& o) const {
  for (int i = 0; i < 4; ++i)
    if (!close(amplitude[i], o.amplitude[i]) || !close(phase[i], o.phase[i])) return false;
  return close(omega, o.omega);
}

std::string Gait::describe() const {
  return fmt::format("A=({:.6g}, {:.6g}, {:.6g}, {:.6g}) omega={:.6g} p=({:.6g}, {:.6g}, {:.6g}, {:.6g})",
                     amplitude[0], amplitude[1], amplitude[2], amplitude[3], omega, phase[0], phase[1],
                     phase[2], phase[3]);
}

Gait Gait::canonical() const {
  Gait g = *this;
  for (int i = 0; i < 4; ++i) {
    double& p = g.phase[i];
    p = wrap_phase(p);
    // The action is A cos(...) = 0 whatever p is.
    if (g.amplitude[i] == 0) p = 0;
    // A constant action A cos p: p and 2 pi - p give the same one.
    if (g.omega == 0 && p > std::numbers::pi) p = kTwoPi - p;
  }
  return g;
}

double GaitAxis::grid_value(uint32_t k) const {
  if (fixed() || points < 2) return min;
  // Weighted form, so the ends are exactly min and max.
  const double n = periodic ? double(points) : double(points - 1);
  return (min * (n - k) + max * k) / n;
}

std::array<GaitAxis, 9> gait_axes(const GaitSearch& s) {
  if (s.amplitude_size() != 4)
    throw std::invalid_argument("gait_search needs 4 amplitude ranges, has " +
                                std::to_string(s.amplitude_size()));
  std::array<GaitAxis, 9> ax;
  for (int i = 0; i < 4; ++i) ax[i] = axis(fmt::format("A{}", i + 1), s.amplitude(i));
  ax[4] = axis("omega", s.omega());
  for (int i = 0; i < 4; ++i) {
    GaitAxis& a = ax[5 + i];
    if (s.phase_size() == 4)
      a = axis(fmt::format("p{}", i + 1), s.phase(i));
    else
      a.name = fmt::format("p{}", i + 1);
    // A whole circle: cos(omega t + min) and cos(omega t + max) are the same gait. Written to 4 or 5 digits
    // (6.2832), it is the exact circle (or circles), so that a sample covers it evenly, a grid's values are
    // its fractions, and the points of a second turn fall on the first's (and are skipped as repeats).
    const double span = a.max - a.min, turns = std::round(span / kTwoPi);
    a.periodic = span >= kTwoPi - kFullCircleSlack;
    if (turns >= 1 && std::abs(span - turns * kTwoPi) <= kFullCircleSlack) a.max = a.min + turns * kTwoPi;
  }
  return ax;
}

size_t GaitList::position(uint64_t index) const {
  const auto it = std::lower_bound(gaits.begin(), gaits.end(), index,
                                   [](const Gait& g, uint64_t i) { return g.index < i; });
  return it != gaits.end() && it->index == index ? size_t(it - gaits.begin()) : gaits.size();
}

uint64_t GaitList::kept_index(uint64_t index) const {
  const auto it = std::lower_bound(repeats.begin(), repeats.end(), index,
                                   [](const auto& r, uint64_t i) { return r.first < i; });
  return it != repeats.end() && it->first == index ? it->second : index;
}

GaitList gait_list(const GaitSearch& s) {
  const auto ax = gait_axes(s);
  GaitList out;
  out.listed = sequence_length(s, ax);
  if (out.listed > kMaxGaits)
    throw std::invalid_argument("gait search lists " + std::to_string(out.listed) + " gaits");
  GaitRepeats repeats(&out);
  if (s.method() == GaitSearch::GRID) {
    for (uint64_t i = 0; i < out.listed; ++i) {
      Gait g;
      g.index = i;
      uint64_t rest = i;
      for (int k = 8; k >= 0; --k) {  // p4 varies fastest
        const uint32_t pts = ax[k].fixed() ? 1 : ax[k].points;
        set(g, k, ax[k].grid_value(uint32_t(rest % pts)));
        rest /= pts;
      }
      repeats.add(g.canonical());
    }
    return out;
  }
  std::vector<int> free;
  for (int k = 0; k < 9; ++k)
    if (!ax[k].fixed()) free.push_back(k);
  if (free.empty()) throw std::invalid_argument("gait search: every parameter is fixed, nothing to sample");
  std::unique_ptr<SobolSequence> sobol;
  std::unique_ptr<HaltonSequence> halton;
  if (s.method() == GaitSearch::SOBOL)
    sobol = std::make_unique<SobolSequence>(int(free.size()), s.seed());
  else
    halton = std::make_unique<HaltonSequence>(int(free.size()), s.seed());
  for (uint64_t i = 0; i < out.listed; ++i) {
    Gait g;
    g.index = i;
    for (int k = 0; k < 9; ++k) set(g, k, ax[k].min);
    const auto u = sobol ? sobol->point(i) : halton->point(i);
    for (size_t j = 0; j < free.size(); ++j) {
      const GaitAxis& a = ax[free[j]];
      set(g, free[j], a.min + u[j] * (a.max - a.min));
    }
    repeats.add(g.canonical());
  }
  return out;
}

uint64_t gait_count(const GaitSearch& s) { return gait_list(s).gaits.size(); }

}  // namespace fishrl
