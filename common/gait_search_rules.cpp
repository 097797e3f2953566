#include "gait_search_rules.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fishrl {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

FieldPath join(FieldPath p, const std::string& name, int index = -1) {
  p.emplace_back(name, index);
  return p;
}

// One parameter's range: min <= max; on a grid, points == 1 exactly when the parameter is fixed.
struct RangeCheck {
  bool grid;
  std::vector<RuleProblem>& out;
  double count = 1;  // gaits on the grid so far
  int free = 0;      // parameters with max > min
  void operator()(const FieldPath& at, double lo, double hi, uint32_t points) {
    if (lo > hi) {
      out.push_back({join(at, "max"), "max " + num(hi) + " is below min " + num(lo)});
      return;
    }
    if (lo < hi) ++free;
    if (!grid) return;  // points only matter on a grid; a sample draws from [min, max]
    if (lo == hi && points > 1)
      out.push_back({join(at, "points"),
                     "min == max fixes this parameter, so points must be 1 (or set max above min)"});
    if (lo < hi && points < 2)
      out.push_back({join(at, "points"),
                     "GRID needs points >= 2 to span min..max (or set min == max to fix the parameter)"});
    count *= points;
  }
};

}  // namespace

std::vector<RuleProblem> gait_search_rules(const RunConfig& cfg) {
  std::vector<RuleProblem> out;
  const auto& job = cfg.job();
  const bool gaits = job.mode() == JobConfig::GAITS;
  const FieldPath base = {{"job", -1}, {"gait_search", -1}};
  if (gaits && !cfg.env().has_fish())
    out.push_back({{{"env", -1}}, "job.mode GAITS runs the fish: give env { fish { ... } }"});
  if (!job.has_gait_search()) {
    if (gaits)
      out.push_back({base,
                     "job.mode GAITS needs job.gait_search { amplitude {...} (4 times) omega {...} } "
                     "(see docs/gait-search.md)"});
    return out;
  }
  const auto& s = job.gait_search();
  // A PIPELINE runs the search first when it names one (amplitudes given) and no finished one (bc_gait_run);
  // an empty gait_search (BC's keep_best / rank_by only) searches nothing.
  const bool searches =
      gaits || (job.mode() == JobConfig::PIPELINE && s.amplitude_size() > 0 && job.bc_gait_run().empty());
  if (searches && !gaits && !cfg.env().has_fish())
    out.push_back({{{"env", -1}}, "a PIPELINE with a gait_search runs the fish: give env { fish { ... } }"});
  // Elsewhere (BC reads only keep_best and rank_by) an empty search is fine; a partial one is not.
  if (s.amplitude_size() != 4 && (searches || s.amplitude_size() != 0))
    out.push_back({join(base, "amplitude"), "give exactly 4 amplitude ranges (head, trunk, tail, y), got " +
                                                std::to_string(s.amplitude_size())});
  if (s.phase_size() != 0 && s.phase_size() != 4)
    out.push_back(
        {join(base, "phase"), "give 4 phase ranges (head, trunk, tail, y) or none (every phase 0), got " +
                                  std::to_string(s.phase_size())});
  if (searches && s.omega().max() <= 0)
    out.push_back({join(base, "omega"),
                   "omega is 0 for every gait: set omega { min: ... max: ... } in radians per L*/U "
                   "(12.566 is St = 2)"});
  const bool grid = s.method() == GaitSearch::GRID;
  RangeCheck check{grid, out};
  for (int i = 0; i < s.amplitude_size(); ++i) {
    const auto& r = s.amplitude(i);
    check(join(base, "amplitude", i), r.min(), r.max(), r.points());
  }
  check(join(base, "omega"), s.omega().min(), s.omega().max(), s.omega().points());
  for (int i = 0; i < s.phase_size(); ++i) {
    const auto& r = s.phase(i);
    check(join(base, "phase", i), r.min(), r.max(), r.points());
  }
  if (grid && check.count > double(kMaxGaits))
    out.push_back({join(base, "method"), "the grid has " + num(check.count) + " gaits, more than " +
                                             std::to_string(kMaxGaits) +
                                             ": use fewer points, or method SOBOL with samples"});
  if (!grid && searches && check.free == 0)
    out.push_back(
        {join(base, "method"),
         "every parameter is fixed (min == max): a SOBOL/HALTON sample needs a range with max > min"});
  // The optimiser (CMA-ES from the first stage's best gait) follows any method: it needs only a start and
  // the boxes of the free parameters, which a grid gives as well as a sample.
  if (s.has_optimiser() && s.optimiser().budget() > 0) {
    const auto& o = s.optimiser();
    const FieldPath at = join(base, "optimiser");
    if (o.lambda() == 1)
      out.push_back({join(at, "lambda"), "lambda is 0 (the default, 4 + floor(3 ln n)) or at least 2"});
    if (check.free == 0 && searches)
      out.push_back({join(at, "budget"),
                     "every parameter is fixed (min == max): the optimiser needs a range with max > min; "
                     "set budget: 0 or free a parameter"});
    const uint32_t lambda =
        o.lambda() ? o.lambda() : 4 + uint32_t(std::floor(3 * std::log(double(std::max(check.free, 1)))));
    if (o.lambda() != 1 && o.budget() < lambda)
      out.push_back({join(at, "budget"), "budget " + std::to_string(o.budget()) +
                                             " is less than one generation of " + std::to_string(lambda) +
                                             " candidates (lambda): CMA-ES would never learn from a "
                                             "result; raise budget to at least " +
                                             std::to_string(lambda) + " or lower lambda"});
  }
  return out;
}

}  // namespace fishrl
