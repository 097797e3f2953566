// The gait search's Pareto front between propulsion and efficiency, and the "best gaits" a preference picks.
//
// Objectives, both maximised: C_T, and eta counted only where C_T > 0. A gait with C_T <= 0 makes drag, and
// the efficiency of making drag means nothing (eta = C_T / C_P is then <= 0 or, with C_P < 0, a positive
// number that rewards drag); so its eta counts as -infinity: it is on the front only if no gait makes
// thrust, and then only the ones with the largest C_T are. Gaits that stopped early (their coefficients cover
// a broken-off motion) and non-finite ones are on no front and in no ranking.
#pragma once
#include <cstddef>
#include <vector>

namespace fishrl {

struct GaitPerformance {
  double ct = 0, eta = 0;
  double ret = 0;      // episode return: the reward with the run's alpha, beta
  bool usable = true;  // ran to the time limit with finite coefficients
};

// Indices into `g` of the non-dominated gaits, by C_T ascending (ties: index order). A gait is dominated when
// another is at least as good in both objectives and better in one; equal points are all kept.
std::vector<size_t> pareto_front(const std::vector<GaitPerformance>& g);

enum class GaitRank { kReturn, kCt, kEta };

// The `n` best usable gaits by return, C_T, or eta (eta only among C_T > 0), best first; ties go to the lower
// index, so the choice is deterministic.
std::vector<size_t> best_gaits(const std::vector<GaitPerformance>& g, GaitRank by, size_t n);

}  // namespace fishrl
