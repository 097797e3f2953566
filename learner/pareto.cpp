#include "pareto.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace fishrl {
namespace {

constexpr double kNone = -std::numeric_limits<double>::infinity();

bool finite(const GaitPerformance& p) { return std::isfinite(p.ct) && std::isfinite(p.eta); }

// eta as an objective: only thrust-producing gaits have one.
double eta_objective(const GaitPerformance& p) { return p.ct > 0 ? p.eta : kNone; }

}  // namespace

std::vector<size_t> pareto_front(const std::vector<GaitPerformance>& g) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < g.size(); ++i)
    if (g[i].usable && finite(g[i])) idx.push_back(i);
  // C_T descending, then eta descending: a sweep sees every gait with a larger C_T before a gait.
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
    if (g[a].ct != g[b].ct) return g[a].ct > g[b].ct;
    return eta_objective(g[a]) > eta_objective(g[b]);
  });
  std::vector<size_t> front;
  double best_eta_above = kNone;  // best eta among gaits with a strictly larger C_T
  bool any_above = false;
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j < idx.size() && g[idx[j]].ct == g[idx[i]].ct) ++j;
    // Within a group of equal C_T only the group's best eta survives; it survives the larger C_T's gaits
    // only if it beats their best eta (equal eta with a larger C_T dominates).
    const double group_eta = eta_objective(g[idx[i]]);
    if (!any_above || group_eta > best_eta_above)
      for (size_t k = i; k < j && eta_objective(g[idx[k]]) == group_eta; ++k) front.push_back(idx[k]);
    best_eta_above = std::max(best_eta_above, group_eta);
    any_above = true;
    i = j;
  }
  std::sort(front.begin(), front.end(),
            [&](size_t a, size_t b) { return g[a].ct != g[b].ct ? g[a].ct < g[b].ct : a < b; });
  return front;
}

std::vector<size_t> best_gaits(const std::vector<GaitPerformance>& g, GaitRank by, size_t n) {
  auto score = [by](const GaitPerformance& p) {
    switch (by) {
      case GaitRank::kReturn:
        return p.ret;
      case GaitRank::kCt:
        return p.ct;
      case GaitRank::kEta:
        return eta_objective(p);
    }
    return kNone;
  };
  std::vector<size_t> idx;
  for (size_t i = 0; i < g.size(); ++i)
    if (g[i].usable && finite(g[i]) && std::isfinite(g[i].ret) && score(g[i]) != kNone) idx.push_back(i);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return score(g[a]) > score(g[b]); });
  if (idx.size() > n) idx.resize(n);
  return idx;
}

}  // namespace fishrl
