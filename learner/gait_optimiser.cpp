#include "gait_optimiser.h"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>

#include "pareto.h"

namespace fishrl {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

double& value(Gait& g, int axis) {
  return axis < 4 ? g.amplitude[axis] : axis == 4 ? g.omega : g.phase[axis - 5];
}
double value(const Gait& g, int axis) {
  return axis < 4 ? g.amplitude[axis] : axis == 4 ? g.omega : g.phase[axis - 5];
}

// A start value inside its axis's box. The first stage's gaits are canonical, so a phase is in [0, 2 pi)
// whatever its range: it is moved by whole turns into [min, min + 2 pi), then, on a range narrower than the
// circle, to the nearer end if it is still outside (only a phase of a zero amplitude can be, and there it
// does not matter). Amplitudes and omega are in their boxes already; clamped against rounding.
double start_value(const GaitAxis& a, int axis, double v) {
  if (axis < 5) return std::clamp(v, a.min, a.max);
  v -= kTwoPi * std::floor((v - a.min) / kTwoPi);
  if (a.periodic || v <= a.max) return std::min(std::max(v, a.min), a.min + kTwoPi);
  return v - a.max <= a.min + kTwoPi - v ? a.max : a.min;
}

}  // namespace

bool has_optimiser(const GaitSearch& s) { return s.has_optimiser() && s.optimiser().budget() > 0; }

double optimiser_fitness(const GaitResult& r) {
  return r.early_stop.empty() && std::isfinite(r.ret) ? -r.ret : std::numeric_limits<double>::quiet_NaN();
}

const GaitResult* optimiser_start(const std::vector<const GaitResult*>& first_stage) {
  std::vector<const GaitResult*> rows;
  std::vector<GaitPerformance> perf;
  for (const auto* r : first_stage)
    if (r) rows.push_back(r), perf.push_back(r->performance());
  const auto best = best_gaits(perf, GaitRank::kReturn, 1);
  return best.empty() ? nullptr : rows[best.front()];
}

GaitOptimiser::GaitOptimiser(const GaitSearch& s, uint64_t first_index, const Gait& start)
    : axes_(gait_axes(s)), first_index_(first_index), budget_(s.optimiser().budget()) {
  if (!has_optimiser(s)) throw std::invalid_argument("GaitOptimiser: gait_search has no optimiser budget");
  for (int k = 0; k < 9; ++k) {
    value(base_, k) = axes_[k].min;
    if (!axes_[k].fixed()) free_.push_back(k);
  }
  if (free_.empty()) throw std::invalid_argument("GaitOptimiser: every parameter is fixed");
  const auto n = Eigen::Index(free_.size());
  CmaesBounds bounds{Eigen::VectorXd(n), Eigen::VectorXd(n), std::vector<bool>(free_.size())};
  Eigen::VectorXd x0(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const GaitAxis& a = axes_[free_[j]];
    bounds.lower[j] = a.min;
    // A phase on the circle wraps with its period, 2 pi, whatever the range's width.
    bounds.upper[j] = a.periodic ? a.min + kTwoPi : a.max;
    bounds.periodic[j] = a.periodic;
    x0[j] = start_value(a, free_[j], value(start, free_[j]));
  }
  CmaesOptions o;
  o.lambda = int(s.optimiser().lambda());
  o.sigma0 = s.optimiser().sigma0();
  o.seed = s.optimiser().seed();
  cmaes_ = std::make_unique<Cmaes>(x0, std::move(bounds), o);
  next_generation();
}

std::string GaitOptimiser::free_names() const {
  std::string out;
  for (int k : free_) out += (out.empty() ? "" : " ") + axes_[k].name;
  return out;
}

Gait GaitOptimiser::gait_of(const Eigen::VectorXd& x, size_t slot) const {
  Gait g = base_;
  for (size_t j = 0; j < free_.size(); ++j) value(g, free_[j]) = x[Eigen::Index(j)];
  g.index = first_index_ + uint64_t(generation_ - 1) * uint64_t(lambda()) + slot;
  return g.canonical();
}

void GaitOptimiser::next_generation() {
  candidates_.clear();
  const uint64_t left = budget_ - evaluations_;
  if (left == 0 || cmaes_->stopped()) return;
  ++generation_;
  const auto xs = cmaes_->ask();
  const size_t count = size_t(std::min<uint64_t>(left, xs.size()));
  for (size_t j = 0; j < count; ++j) candidates_.push_back(gait_of(xs[j], j));
  f_.assign(xs.size(), std::numeric_limits<double>::quiet_NaN());
  told_.assign(count, false);
}

bool GaitOptimiser::add(size_t slot, const GaitResult& r) {
  if (slot >= candidates_.size())
    throw std::logic_error(
        fmt::format("GaitOptimiser::add: generation {} has no candidate {}", generation_, slot));
  if (told_[slot])
    throw std::logic_error(fmt::format(
        "GaitOptimiser::add: candidate {} of generation {} has a result already", slot, generation_));
  if (!r.gait.same_parameters(candidates_[slot]))
    throw std::logic_error(
        fmt::format("GaitOptimiser::add: candidate {} of generation {} is {}, the result is of {}", slot,
                    generation_, candidates_[slot].describe(), r.gait.describe()));
  f_[slot] = optimiser_fitness(r);
  told_[slot] = true;
  ++evaluations_;
  if (!std::all_of(told_.begin(), told_.end(), [](bool t) { return t; })) return false;
  // A whole generation is told; the budget's last, partial one only ends the stage.
  if (candidates_.size() == size_t(lambda())) cmaes_->tell(f_);
  next_generation();
  return true;
}

size_t GaitOptimiser::replay(const std::vector<const GaitResult*>& rows, const std::string& path) {
  auto where = [&](const GaitResult& r) { return path + ":" + std::to_string(r.line) + ": "; };
  const std::string what_to_do =
      "the optimiser's rows were made with another job.gait_search (its ranges or its optimiser), other "
      "first-stage results, or another build. Use a new --run-dir, or delete the rows of stage 'cmaes ...' "
      "to start the optimiser again";
  std::map<uint64_t, const GaitResult*> by_index;
  for (const auto* r : rows) {
    const auto [it, fresh] = by_index.emplace(r->gait.index, r);
    if (!fresh && !it->second->gait.canonical().same_parameters(r->gait.canonical()))
      throw GaitsCsvError(where(*r) +
                          fmt::format("gait {} appears twice with other parameters (line {}): ",
                                      r->gait.index, it->second->line) +
                          what_to_do);
  }
  size_t used = 0;
  while (!done()) {
    std::vector<std::pair<size_t, const GaitResult*>> found;
    for (size_t slot = 0; slot < candidates_.size(); ++slot) {
      const auto it = by_index.find(candidates_[slot].index);
      if (it == by_index.end()) continue;
      const GaitResult& r = *it->second;
      if (optimiser_generation(r.stage) != generation_ ||
          !r.gait.canonical().same_parameters(candidates_[slot]))
        throw GaitsCsvError(where(r) +
                            fmt::format("gait {} ({}) was {} but the optimiser now gives {} ({}, "
                                        "candidate {}): ",
                                        r.gait.index, r.stage, r.gait.describe(),
                                        candidates_[slot].describe(), stage(), slot) +
                            what_to_do);
      found.emplace_back(slot, &r);
    }
    const size_t slots = candidates_.size();
    for (const auto& [slot, r] : found) {
      by_index.erase(r->gait.index);
      GaitResult told = *r;
      told.gait = candidates_[slot];
      add(slot, told);
      ++used;
    }
    if (found.size() < slots) break;  // that generation's other candidates run now
  }
  if (!by_index.empty()) {
    const GaitResult* first = nullptr;
    for (const auto& [i, r] : by_index)
      if (!first || r->line < first->line) first = r;
    throw GaitsCsvError(
        where(*first) +
        fmt::format(
            "gait {} ({}) is not a candidate the optimiser can have reached: {} ({} of a budget of {} "
            "episodes told, {}); ",
            first->gait.index, first->stage,
            done() ? "the optimiser is done before it" : "it is beyond the generation now running",
            evaluations_, budget_, done() ? "done" : stage() + " incomplete") +
        what_to_do);
  }
  return used;
}

}  // namespace fishrl
