// The C_T-eta front against a hand-made set, and the preference rankings.
#include <gtest/gtest.h>

#include <cmath>

#include "pareto.h"

using namespace fishrl;

namespace {
GaitPerformance p(double ct, double eta, double ret = 0, bool usable = true) {
  return {ct, eta, ret, usable};
}
}  // namespace

TEST(Pareto, HandMadeFront) {
  const std::vector<GaitPerformance> g = {
      p(0.10, 0.30),            // 0: on the front (most efficient)
      p(0.20, 0.20),            // 1: on the front
      p(0.15, 0.15),            // 2: dominated by 1
      p(0.30, 0.10),            // 3: on the front (most thrust)
      p(0.30, 0.05),            // 4: dominated by 3 (same C_T, less eta)
      p(0.20, 0.20),            // 5: equal to 1: kept too
      p(0.10, 0.30 - 1e-9),     // 6: just dominated by 0
      p(-0.05, 0.90),           // 7: drag: its eta does not count, dominated
      p(0.40, 0.50, 0, false),  // 8: would dominate all, but stopped early
      p(0.35, std::nan("")),    // 9: not finite
  };
  EXPECT_EQ(pareto_front(g), (std::vector<size_t>{0, 1, 5, 3}));  // by C_T ascending
}

TEST(Pareto, EqualCtKeepsTheBestEtaOnly) {
  EXPECT_EQ(pareto_front({p(0.2, 0.1), p(0.2, 0.3), p(0.2, 0.3)}), (std::vector<size_t>{1, 2}));
}

TEST(Pareto, EqualEtaWithMoreThrustDominates) {
  EXPECT_EQ(pareto_front({p(0.1, 0.2), p(0.3, 0.2)}), (std::vector<size_t>{1}));
}

TEST(Pareto, NoThrustAnywhereLeavesTheLeastDrag) {
  // Every C_T <= 0: eta is meaningless for all, so only the largest C_T (ties kept) remains.
  EXPECT_EQ(pareto_front({p(-0.3, 0.5), p(-0.1, -0.2), p(0.0, 0.0), p(0.0, 0.7), p(-0.2, 0.9)}),
            (std::vector<size_t>{2, 3}));
  EXPECT_TRUE(pareto_front({}).empty());
  EXPECT_TRUE(pareto_front({p(0.1, 0.1, 0, false)}).empty());
}

TEST(Pareto, BestGaitsByReturnCtEta) {
  const std::vector<GaitPerformance> g = {
      p(0.10, 0.30, -5), p(0.20, 0.20, -1),       p(-0.1, 0.90, 3),
      p(0.30, 0.10, -1), p(0.50, 0.60, 9, false),  // stopped early: never best
  };
  EXPECT_EQ(best_gaits(g, GaitRank::kReturn, 3),
            (std::vector<size_t>{2, 1, 3}));  // tie -1: lower index first
  EXPECT_EQ(best_gaits(g, GaitRank::kCt, 2), (std::vector<size_t>{3, 1}));
  // eta only among C_T > 0: the drag gait's 0.9 does not count.
  EXPECT_EQ(best_gaits(g, GaitRank::kEta, 10), (std::vector<size_t>{0, 1, 3}));
  EXPECT_TRUE(best_gaits(g, GaitRank::kCt, 0).empty());
}
