// A gait is never run twice: canonical phases (wrapped, 0 on a zero amplitude), repeats skipped and counted
// with the first kept, indices kept as positions in the raw sequence; the whole 9-parameter family sampled.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "config_load.h"
#include "gait_repeats.h"
#include "gait_sampler.h"

using namespace fishrl;

namespace {

constexpr double kPi = std::numbers::pi, kTwoPi = 2 * std::numbers::pi;

GaitSearch search(const std::string& text) {
  return parse_config_text("env { fish {} } job { mode: GAITS gait_search { " + text + " } }", "test.pbtxt")
      .job()
      .gait_search();
}

// deploy/configs/quick.pbtxt's search (as of this test).
const std::string kQuick =
    "amplitude { min: 0 max: 0 } amplitude { min: 0 max: 0.02 points: 3 } "
    "amplitude { min: 0.01 max: 0.03 points: 3 } amplitude { min: 0 max: 0 } "
    "omega { min: 6.2832 max: 12.5664 points: 3 } phase { min: 0 max: 0 } "
    "phase { min: 0 max: 3.1416 points: 2 } phase { min: 0 max: 0 } phase { min: 0 max: 0 }";

// The whole family: every amplitude, omega and every phase on the full circle free.
const std::string kFull =
    "amplitude { min: 0 max: 0.02 } amplitude { min: 0 max: 0.03 } amplitude { min: 0 max: 0.03 } "
    "amplitude { min: 0 max: 0.02 } omega { min: 6.2832 max: 18.85 } phase { min: 0 max: 6.2832 } "
    "phase { min: 0 max: 6.2832 } phase { min: 0 max: 6.2832 } phase { min: 0 max: 6.2832 } ";

Gait gait(std::array<double, 4> a, double omega, std::array<double, 4> p) {
  Gait g;
  g.amplitude = a;
  g.omega = omega;
  g.phase = p;
  return g;
}

std::array<double, 9> params(const Gait& g) {
  return {g.amplitude[0], g.amplitude[1], g.amplitude[2], g.amplitude[3], g.omega,
          g.phase[0],     g.phase[1],     g.phase[2],     g.phase[3]};
}

void expect_canonical(const Gait& g) {
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(g.phase[i], 0.0) << g.describe();
    EXPECT_FALSE(std::signbit(g.phase[i])) << g.describe();  // no -0: one key, one CSV text
    EXPECT_LT(g.phase[i], kTwoPi) << g.describe();
    if (g.amplitude[i] == 0) {
      EXPECT_EQ(g.phase[i], 0.0) << g.describe();
    }
  }
  EXPECT_EQ(params(g.canonical()), params(g));
}

}  // namespace

TEST(GaitCanonical, PhasesWrapOntoTheCircleAndZeroAmplitudesLoseTheirPhase) {
  const double a = 0.01;
  const Gait g = gait({a, a, a, a}, 6, {-kPi / 2, kTwoPi - 1e-15, -1e-15, 7}).canonical();
  EXPECT_NEAR(g.phase[0], 1.5 * kPi, 1e-15);
  EXPECT_EQ(g.phase[1], 0.0);  // 2 pi - 1e-15 is 0
  EXPECT_EQ(g.phase[2], 0.0);
  EXPECT_FALSE(std::signbit(g.phase[2]));
  EXPECT_NEAR(g.phase[3], 7 - kTwoPi, 1e-15);
  expect_canonical(g);
  // A phase already on the circle keeps its bits (grid values stay exact); 2 pi is 0.
  const Gait h = gait({a, a, a, a}, 6, {kPi, kPi / 3, kTwoPi, 1e-300}).canonical();
  EXPECT_EQ(h.phase[0], kPi);
  EXPECT_EQ(h.phase[1], kPi / 3);
  EXPECT_EQ(h.phase[2], 0.0);
  EXPECT_EQ(h.phase[3], 0.0);
  // A cos(...) with A = 0 is 0 whatever the phase.
  const Gait z = gait({0, a, 0, 0}, 6, {1, 2, 3, -4}).canonical();
  EXPECT_EQ(z.phase, (std::array<double, 4>{0, 2, 0, 0}));
  // omega = 0: the constant action A cos p, the same for p and 2 pi - p.
  const Gait c = gait({a, a, a, a}, 0, {1.5 * kPi, 0.5 * kPi, -1, kPi}).canonical();
  EXPECT_NEAR(c.phase[0], 0.5 * kPi, 1e-15);
  EXPECT_EQ(c.phase[1], 0.5 * kPi);
  EXPECT_NEAR(c.phase[2], 1.0, 1e-15);
  EXPECT_EQ(c.phase[3], kPi);
  expect_canonical(c);
}

TEST(GaitCanonical, QuickGridSkipsItsNineRepeatsAndKeepsTheIndices) {
  const auto s = search(kQuick);
  const GaitList l = gait_list(s);
  EXPECT_EQ(l.listed, 54u);
  EXPECT_EQ(l.gaits.size(), 45u);
  EXPECT_EQ(l.duplicates(), 9u);
  EXPECT_EQ(gait_count(s), 45u);
  ASSERT_EQ(l.repeats.size(), 9u);
  // Indices are raw grid positions (p2 fastest: odd = p2 3.1416): the A2 = 0 block is indices 0-17, and
  // its odd ones (p2 = pi on no trunk motion) repeat the even one before them.
  for (size_t k = 0; k < 9; ++k) {
    EXPECT_EQ(l.repeats[k].first, 2 * k + 1);
    EXPECT_EQ(l.repeats[k].second, 2 * k);
    EXPECT_EQ(l.kept_index(2 * k + 1), 2 * k);
    EXPECT_EQ(l.position(2 * k + 1), l.gaits.size());
  }
  EXPECT_EQ(l.kept_index(30), 30u);
  std::set<uint64_t> idx;
  for (const auto& g : l.gaits) {
    idx.insert(g.index);
    expect_canonical(g);
    EXPECT_EQ(l.position(g.index), size_t(&g - l.gaits.data()));
  }
  EXPECT_EQ(idx.size(), 45u);
  EXPECT_EQ(*idx.rbegin(), 53u);
  // Past the A2 = 0 block every grid point is its own gait, at its old index: gait 19 is A2 0.01,
  // A3 0.01, omega 6.2832, p2 3.1416 as before.
  const Gait& g19 = l.gaits[l.position(19)];
  EXPECT_EQ(g19.amplitude[1], 0.01);
  EXPECT_EQ(g19.amplitude[2], 0.01);
  EXPECT_EQ(g19.omega, 6.2832);
  EXPECT_EQ(g19.phase[1], 3.1416);
  // No two kept gaits are the same.
  for (size_t i = 0; i < l.gaits.size(); ++i)
    for (size_t j = i + 1; j < l.gaits.size(); ++j) EXPECT_FALSE(l.gaits[i].same_parameters(l.gaits[j]));
}

TEST(GaitCanonical, AFullCircleWrittenRoundIsTheExactCircle) {
  // 6.2832 is 2 pi: the grid's values are the circle's quarters exactly, and its end (= 0) is left out.
  const auto l = gait_list(
      search("amplitude { min: 0.01 max: 0.01 } amplitude { min: 0 max: 0 } amplitude { min: 0 max: 0 } "
             "amplitude { min: 0 max: 0 } omega { min: 6 max: 6 } phase { min: 0 max: 6.2832 points: 4 } "
             "phase { min: 0 max: 0 } phase { min: 0 max: 0 } phase { min: 0 max: 0 }"));
  ASSERT_EQ(l.gaits.size(), 4u);
  EXPECT_EQ(l.gaits[1].phase[0], kPi / 2);
  EXPECT_EQ(l.gaits[2].phase[0], kPi);
  EXPECT_EQ(l.gaits[3].phase[0], 1.5 * kPi);
  // -pi .. pi: the same four phases, wrapped (-pi + 2 pi is pi exactly).
  const auto m = gait_list(
      search("amplitude { min: 0.01 max: 0.01 } amplitude { min: 0 max: 0 } amplitude { min: 0 max: 0 } "
             "amplitude { min: 0 max: 0 } omega { min: 6 max: 6 } "
             "phase { min: -3.141592653589793 max: 3.141592653589793 points: 4 } "
             "phase { min: 0 max: 0 } phase { min: 0 max: 0 } phase { min: 0 max: 0 }"));
  std::set<double> p;
  for (const auto& g : m.gaits) p.insert(g.phase[0]);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(*p.begin(), 0.0);
  EXPECT_EQ(p.count(kPi), 1u);
  EXPECT_NEAR(*p.rbegin(), 1.5 * kPi, 1e-15);
  // Two turns (-6.2832 .. 6.2832, 8 points): each phase twice, the second (round-off apart) a repeat.
  const auto w = gait_list(search(
      "amplitude { min: 0.01 max: 0.01 } amplitude { min: 0 max: 0 } amplitude { min: 0 max: 0 } "
      "amplitude { min: 0 max: 0 } omega { min: 6 max: 6 } phase { min: -6.2832 max: 6.2832 points: 8 } "
      "phase { min: 0 max: 0 } phase { min: 0 max: 0 } phase { min: 0 max: 0 }"));
  EXPECT_EQ(w.listed, 8u);
  EXPECT_EQ(w.gaits.size(), 4u);
  for (const auto& [skipped, kept] : w.repeats) EXPECT_EQ(skipped, kept + 4);
}

TEST(GaitCanonical, RepeatsAreFoundWithinTheToleranceAcrossACellEdge) {
  GaitList l;
  GaitRepeats r(&l);
  // 0.0005 is an edge of the finder's cells: the two sides must still meet.
  const double a = 0.0005;
  Gait g = gait({a, 0.01, 0.02, 0}, 6.2832, {0, 1, 2, 0});
  for (uint64_t i = 0; i < 6; ++i) {
    Gait x = g;
    x.index = i;
    if (i == 1) x.amplitude[0] = std::nextafter(a, 0.0);  // just below the edge: a repeat of gait 0
    if (i == 2) x.phase[2] = 2 + 1e-10;                   // within relative 1e-9: a repeat
    if (i == 3) x.phase[2] = 2 + 1e-6;                    // a different gait
    if (i == 4) x.omega = 6.2832 * (1 + 5e-10);           // a repeat
    if (i == 5) x.amplitude[3] = 1e-6;                    // a different gait
    r.add(x);
  }
  ASSERT_EQ(l.gaits.size(), 3u);
  EXPECT_EQ(l.gaits[1].index, 3u);
  EXPECT_EQ(l.gaits[2].index, 5u);
  using P = std::pair<uint64_t, uint64_t>;
  EXPECT_EQ(l.repeats, (std::vector<P>{{1, 0}, {2, 0}, {4, 0}}));
}

TEST(GaitCanonical, NineDimensionalGridCountsItsRepeats) {
  // 2 points per parameter: 512 grid points. A DOF is (A 0, p any) once or (A 0.02, p 0 or pi): 3 ways,
  // so 3^4 x 2 omegas = 162 distinct gaits.
  const auto l =
      gait_list(search("amplitude { min: 0 max: 0.02 points: 2 } amplitude { min: 0 max: 0.02 points: 2 } "
                       "amplitude { min: 0 max: 0.02 points: 2 } amplitude { min: 0 max: 0.02 points: 2 } "
                       "omega { min: 6 max: 12 points: 2 } phase { min: 0 max: 6.2832 points: 2 } "
                       "phase { min: 0 max: 6.2832 points: 2 } phase { min: 0 max: 6.2832 points: 2 } "
                       "phase { min: 0 max: 6.2832 points: 2 }"));
  EXPECT_EQ(l.listed, 512u);
  EXPECT_EQ(l.gaits.size(), 162u);
  for (const auto& g : l.gaits) expect_canonical(g);
  // At scale: 3 amplitudes and 4 phases per DOF, 4 omegas: 82944 listed, (1 + 2 x 4)^4 x 4 = 26244 distinct.
  std::string big;
  for (int i = 0; i < 4; ++i) big += "amplitude { min: 0 max: 0.03 points: 3 } ";
  big += "omega { min: 6 max: 18 points: 4 } ";
  for (int i = 0; i < 4; ++i) big += "phase { min: 0 max: 6.2832 points: 4 } ";
  const auto b = gait_list(search(big));
  EXPECT_EQ(b.listed, 82944u);
  EXPECT_EQ(b.gaits.size(), 26244u);
}

TEST(GaitCanonical, NineDimensionalSamplesHaveNoRepeatsAndCoverEveryAxis) {
  const double lo[9] = {0, 0, 0, 0, 6.2832, 0, 0, 0, 0};
  const double hi[9] = {0.02, 0.03, 0.03, 0.02, 18.85, kTwoPi, kTwoPi, kTwoPi, kTwoPi};
  for (const char* method : {"SOBOL", "HALTON"})
    for (int seed : {0, 7}) {
      const auto l = gait_list(
          search(kFull + "method: " + std::string(method) + " samples: 128 seed: " + std::to_string(seed)));
      EXPECT_EQ(l.listed, 128u);
      ASSERT_EQ(l.gaits.size(), 128u) << method << " seed " << seed;
      for (size_t i = 0; i < l.gaits.size(); ++i) {
        EXPECT_EQ(l.gaits[i].index, i);
        expect_canonical(l.gaits[i]);
        for (size_t j = 0; j < i; ++j) EXPECT_FALSE(l.gaits[i].same_parameters(l.gaits[j])) << i << " " << j;
      }
      // Every axis is covered: in 8 equal slices of its range, each holds 128 / 8 gaits (Sobol: exactly,
      // a net; Halton: base b's 1D strata are b^k, so only roughly).
      for (int d = 0; d < 9; ++d) {
        std::vector<int> slice(8, 0);
        for (const auto& g : l.gaits) {
          const double u = (params(g)[d] - lo[d]) / (hi[d] - lo[d]);
          ASSERT_TRUE(u >= 0 && u < 1) << method << " axis " << d << " u " << u;
          ++slice[size_t(u * 8)];
        }
        for (int c : slice) {
          if (std::string(method) == "SOBOL")
            EXPECT_EQ(c, 16) << "seed " << seed << " axis " << d;
          else
            EXPECT_TRUE(c >= 8 && c <= 24) << "seed " << seed << " axis " << d << " " << c;
        }
      }
    }
}
