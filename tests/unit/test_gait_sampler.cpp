// The gait list: grid counts and order, ranges, determinism; Sobol and Halton values and stratification.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "config_load.h"
#include "gait_sampler.h"
#include "low_discrepancy.h"

using namespace fishrl;

namespace {

GaitSearch search(const std::string& text) {
  return parse_config_text("env { fish {} } job { mode: GAITS gait_search { " + text + " } }", "test.pbtxt")
      .job()
      .gait_search();
}

const std::string kAmps =
    "amplitude { min: 0.01 max: 0.03 points: 3 } amplitude { min: 0.02 max: 0.02 } "
    "amplitude { min: 0 max: 0.03 points: 4 } amplitude { min: 0 max: 0 } ";

// Cells of a stratification: exactly one point in each [k/n, (k+1)/n). Unscrambled Halton points sit on the
// cells' left edges, where a sum of b^-j may round just below (1/3 -> 0.333...3): hence the 1e-9.
bool one_per_cell(const std::vector<double>& x, size_t n) {
  std::vector<int> count(n, 0);
  for (double v : x) {
    if (!(v >= 0 && v < 1)) return false;
    ++count[std::min(n - 1, size_t(v * double(n) + 1e-9))];
  }
  for (int c : count)
    if (c != 1) return false;
  return true;
}

}  // namespace

TEST(GaitSampler, GridCountIsTheProductOfFreeAxes) {
  const auto s = search(kAmps +
                        "omega { min: 6 max: 12 points: 2 } phase { min: 0 max: 0 } "
                        "phase { min: 0 max: 1 points: 5 } phase { min: 0 max: 0 } phase { min: 0 max: 0 }");
  EXPECT_EQ(gait_count(s), 3u * 4u * 2u * 5u);  // p2 is free on a non-zero A2: no repeats
  const auto g = gait_list(s).gaits;
  ASSERT_EQ(g.size(), 120u);
  for (size_t i = 0; i < g.size(); ++i) EXPECT_EQ(g[i].index, i);
  // p4 varies fastest, then p3 ..., A1 slowest; fixed axes hold their value; ends are exact.
  EXPECT_DOUBLE_EQ(g[0].phase[1], 0.0);
  EXPECT_DOUBLE_EQ(g[1].phase[1], 0.25);
  EXPECT_DOUBLE_EQ(g[4].phase[1], 1.0);
  EXPECT_DOUBLE_EQ(g[5].omega, 12.0);
  EXPECT_DOUBLE_EQ(g[10].amplitude[2], 0.01);
  EXPECT_DOUBLE_EQ(g[119].amplitude[0], 0.03);
  EXPECT_DOUBLE_EQ(g[119].amplitude[2], 0.03);
  for (const auto& x : g) {
    EXPECT_DOUBLE_EQ(x.amplitude[1], 0.02);
    EXPECT_DOUBLE_EQ(x.amplitude[3], 0.0);
    EXPECT_DOUBLE_EQ(x.phase[0], 0.0);
  }
  // Every combination once.
  std::set<std::array<double, 9>> seen;
  for (const auto& x : g)
    seen.insert({x.amplitude[0], x.amplitude[1], x.amplitude[2], x.amplitude[3], x.omega, x.phase[0],
                 x.phase[1], x.phase[2], x.phase[3]});
  EXPECT_EQ(seen.size(), g.size());
}

TEST(GaitSampler, NoPhasesMeansPhasesZeroAndAllFixedIsOneGait) {
  const auto s = search(
      "amplitude { min: 0.01 max: 0.01 } amplitude { min: 0 max: 0 } amplitude { min: 0 max: 0 } "
      "amplitude { min: 0 max: 0 } omega { min: 6 max: 6 }");
  const auto g = gait_list(s).gaits;
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].phase, (std::array<double, 4>{0, 0, 0, 0}));
  const auto t = g[0].to_proto();
  EXPECT_EQ(t.amplitude_size(), 4);
  EXPECT_EQ(t.phase_size(), 4);
  EXPECT_DOUBLE_EQ(t.omega(), 6.0);
}

TEST(GaitSampler, FullCirclePhaseLeavesTheRepeatedEndOut) {
  const auto s = search(kAmps +
                        "omega { min: 6 max: 6 } phase { min: 0 max: 0 } phase { min: 0 max: 0 } "
                        "phase { min: 0 max: 6.283185307179586 points: 4 } phase { min: 0 max: 0 }");
  const auto l = gait_list(s);
  // 3 A1 x 4 A3 x 4 p3, but on A3 = 0 the 4 phases are one gait: 3 x 3 repeats of it.
  EXPECT_EQ(l.listed, 3u * 4u * 4u);
  ASSERT_EQ(l.gaits.size(), 3u * 4u * 4u - 9u);
  std::set<double> p;
  for (const auto& x : l.gaits) p.insert(x.phase[2]);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(*p.rbegin(), 1.5 * std::numbers::pi, 1e-12);  // 0, pi/2, pi, 3pi/2: no 2 pi
}

TEST(GaitSampler, SameConfigSameList) {
  for (const char* method : {"GRID", "SOBOL", "HALTON"}) {
    const std::string text =
        kAmps + "omega { min: 6 max: 12 points: 2 } method: " + method + " samples: 37 seed: 5";
    const auto a = gait_list(search(text)).gaits, b = gait_list(search(text)).gaits;
    ASSERT_EQ(a.size(), b.size()) << method;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].index, b[i].index);
      EXPECT_EQ(a[i].amplitude, b[i].amplitude) << method << " gait " << i;
      EXPECT_EQ(a[i].omega, b[i].omega);
      EXPECT_EQ(a[i].phase, b[i].phase);
    }
  }
}

TEST(GaitSampler, SamplesStayInRangesAndFixedAxesStayFixed) {
  for (const char* method : {"SOBOL", "HALTON"})
    for (int seed : {0, 3}) {
      const auto s = search(kAmps +
                            "omega { min: 5 max: 20 } phase { min: 0 max: 0 } phase { min: -1 max: 1 } "
                            "phase { min: 0 max: 6.283185307179586 } phase { min: 0.5 max: 0.5 } method: " +
                            method + " samples: 200 seed: " + std::to_string(seed));
      const auto g = gait_list(s).gaits;
      ASSERT_EQ(g.size(), 200u);
      for (const auto& x : g) {
        EXPECT_GE(x.amplitude[0], 0.01);
        EXPECT_LT(x.amplitude[0], 0.03);
        EXPECT_EQ(x.amplitude[1], 0.02);
        EXPECT_GE(x.amplitude[2], 0.0);
        EXPECT_LT(x.amplitude[2], 0.03);
        EXPECT_EQ(x.amplitude[3], 0.0);
        EXPECT_GE(x.omega, 5.0);
        EXPECT_LT(x.omega, 20.0);
        EXPECT_EQ(x.phase[0], 0.0);
        // [-1, 1) wrapped onto the circle: [0, 1) and [2 pi - 1, 2 pi).
        EXPECT_TRUE(x.phase[1] >= 0 && (x.phase[1] < 1.0 || x.phase[1] >= 2 * std::numbers::pi - 1.0))
            << x.phase[1];
        EXPECT_LT(x.phase[1], 2 * std::numbers::pi);
        EXPECT_EQ(x.phase[3], 0.0);  // fixed at 0.5, but on A4 = 0: canonical 0
      }
    }
}

TEST(GaitSampler, LargerBudgetExtendsTheSameSample) {
  const std::string base = kAmps + "omega { min: 5 max: 20 } method: SOBOL seed: 9 samples: ";
  const auto a = gait_list(search(base + "16")).gaits, b = gait_list(search(base + "64")).gaits;
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].same_parameters(b[i])) << i;
}

TEST(LowDiscrepancy, SobolFirstPointsAreTheKnownOnes) {
  // Joe & Kuo / scipy (unscrambled), dimensions 1 and 2, Gray-code order.
  const double want[8][2] = {{0, 0},         {0.5, 0.5},     {0.75, 0.25},   {0.25, 0.75},
                             {0.375, 0.375}, {0.875, 0.875}, {0.625, 0.125}, {0.125, 0.625}};
  SobolSequence s(2, 0);
  for (int i = 0; i < 8; ++i) {
    const auto p = s.point(i);
    EXPECT_DOUBLE_EQ(p[0], want[i][0]) << i;
    EXPECT_DOUBLE_EQ(p[1], want[i][1]) << i;
  }
}

TEST(LowDiscrepancy, SobolIsStratifiedInEveryDimensionAndInTheFirstTwo) {
  for (uint64_t seed : {0ull, 12345ull}) {
    SobolSequence s(kMaxLowDiscrepancyDims, seed);
    for (int m : {4, 7, 10}) {
      const size_t n = size_t(1) << m;
      std::vector<std::vector<double>> pts;
      for (size_t i = 0; i < n; ++i) pts.push_back(s.point(i));
      for (int d = 0; d < kMaxLowDiscrepancyDims; ++d) {
        std::vector<double> x;
        for (auto& p : pts) x.push_back(p[d]);
        EXPECT_TRUE(one_per_cell(x, n)) << "seed " << seed << " m " << m << " dim " << d;
      }
      // (0, m, 2)-net in dimensions 1-2: one point in every 2^-a x 2^-b box, a + b = m.
      for (int a = 0; a <= m; ++a) {
        const size_t na = size_t(1) << a, nb = size_t(1) << (m - a);
        std::vector<int> box(n, 0);
        for (auto& p : pts) ++box[size_t(p[0] * double(na)) * nb + size_t(p[1] * double(nb))];
        for (int c : box) ASSERT_EQ(c, 1) << "seed " << seed << " m " << m << " a " << a;
      }
    }
  }
}

TEST(LowDiscrepancy, HaltonIsStratifiedPerBase) {
  for (uint64_t seed : {0ull, 77ull}) {
    HaltonSequence h(kMaxLowDiscrepancyDims, seed);
    for (int d = 0; d < kMaxLowDiscrepancyDims; ++d) {
      const int b = HaltonSequence::base(d);
      for (int k = 1; k <= 3; ++k) {
        const size_t n = size_t(std::pow(b, k));
        if (n > 20000) continue;
        std::vector<double> x;
        for (size_t i = 0; i < n; ++i) x.push_back(h.point(i)[d]);
        EXPECT_TRUE(one_per_cell(x, n)) << "seed " << seed << " base " << b << " k " << k;
      }
    }
  }
  // Unscrambled: the radical inverse itself.
  HaltonSequence h(2, 0);
  EXPECT_DOUBLE_EQ(h.point(1)[0], 0.5);
  EXPECT_DOUBLE_EQ(h.point(3)[0], 0.75);
  EXPECT_NEAR(h.point(1)[1], 1.0 / 3, 1e-15);
  EXPECT_NEAR(h.point(5)[1], 2.0 / 3 + 1.0 / 9, 1e-15);
}

TEST(LowDiscrepancy, SeedChangesThePoints) {
  SobolSequence a(3, 1), b(3, 2);
  HaltonSequence c(3, 1), d(3, 2);
  EXPECT_NE(a.point(5), b.point(5));
  EXPECT_NE(c.point(5), d.point(5));
  EXPECT_THROW(SobolSequence(10, 0), std::invalid_argument);
}
