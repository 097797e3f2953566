// Small pieces of the flow tools: strict number lists, the snapshot schedule, the dominant period of a
// motion, the analysis window and its phases, and the fish outline used for pictures and surface samples.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis_window.h"
#include "dominant_period.h"
#include "fish_shape.h"
#include "number_list.h"
#include "step_schedule.h"

using namespace fishrl;

TEST(NumberList, ParsesAndRefusesWithTheOptionNamed) {
  EXPECT_EQ(tools::parse_number_list("0.5, 1,2e-1", "--times"), (std::vector<double>{0.5, 1, 0.2}));
  for (const char* bad : {"", "1,", "1,,2", "1.5x", "nan", "1e999", "abc"}) {
    try {
      tools::parse_number_list(bad, "--times");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--times"), std::string::npos) << e.what();
    }
  }
}

TEST(StepSchedule, ServesEachTimeOnceAtTheFirstStepEndingAtOrAfterIt) {
  tools::StepSchedule s({1.5, 0.0, 0.031, 1.5}, 0.01);
  std::vector<std::vector<std::size_t>> got;
  for (int n = 0; n < 200; ++n) {
    auto d = s.due((n + 1) * 0.01);
    if (!d.empty()) got.push_back(d), got.back().push_back(n);  // indices, then the step
  }
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0], (std::vector<std::size_t>{1, 0}));       // t = 0: the first step
  EXPECT_EQ(got[1], (std::vector<std::size_t>{2, 3}));       // 0.031: step 3 ends at 0.04
  EXPECT_EQ(got[2], (std::vector<std::size_t>{0, 3, 149}));  // 1.5 (twice): step 149 ends at 1.5
  EXPECT_TRUE(s.pending().empty());
  tools::StepSchedule late({5.0}, 0.01);
  late.due(1.0);
  EXPECT_EQ(late.pending(), (std::vector<std::size_t>{0}));
}

TEST(DominantPeriod, FindsTheFrequencyOfANoisyBiasedCosine) {
  const double dt = 0.01, f = 1.4992;
  std::vector<double> x;
  for (int n = 0; n < 400; ++n) {
    const double t = n * dt;
    // A mean offset, a start-up ramp and a weaker harmonic must not move the peak.
    x.push_back(-0.3 + 0.3 * std::cos(2 * std::numbers::pi * f * t) +
                0.05 * std::cos(6 * std::numbers::pi * f * t) + 0.1 * std::exp(-t / 0.1));
  }
  const auto d = tools::dominant_period(x, dt);
  ASSERT_TRUE(d.found);
  EXPECT_NEAR(d.frequency, f, 0.02 * f);
  EXPECT_NEAR(d.amplitude, 0.3, 0.05);
  EXPECT_FALSE(tools::dominant_period(std::vector<double>(100, 0.7), dt).found);
}

TEST(AnalysisWindow, LastWholePeriodAndPhasesOfTheGait) {
  TrigGait g;
  g.set_omega(9.42);
  const auto p = flow::motion_period(g, {}, 0.01);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->source, "gait omega");
  const auto w = flow::last_whole_period(p, 200, 0.01);
  EXPECT_EQ(w.last_step, 199u);
  EXPECT_EQ(w.last_step - w.first_step + 1, 67u);  // round(0.667 / 0.01)
  EXPECT_TRUE(w.whole_period);
  const auto t = flow::phase_times(w, 4);
  ASSERT_EQ(t.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_GE(t[k], w.t0);
    EXPECT_LE(t[k], w.t1);
    if (k) {
      EXPECT_NEAR(t[k] - t[k - 1], p->period / 4, 1e-9);
    }
    // Each is a quarter phase of the gait, omega t = 0 mod pi / 2.
    const double ph = std::fmod(t[k] / p->period * 4, 1.0);
    EXPECT_TRUE(ph < 1e-9 || ph > 1 - 1e-9) << t[k];
  }
  const auto short_w = flow::last_whole_period(p, 30, 0.01);
  EXPECT_FALSE(short_w.whole_period);
  EXPECT_EQ(short_w.first_step, 0u);
  EXPECT_FALSE(flow::motion_period(std::nullopt, std::vector<double>(50, 0.0), 0.01));
}

TEST(FishShape, NormalsPointOutOfTheBodyAndTheBodyCoversItsMidline) {
  FishConfig c;
  const flow::FishShape shape(c);
  fish::State q;
  q.theta_rad = {0.2, -0.3, 0.5};
  q.y_links = 0.4;
  const auto st = shape.stations(q, 8);
  ASSERT_EQ(st.size(), 48u);
  int checked = 0;
  for (const auto& s : st) {
    EXPECT_NEAR(std::hypot(s.normal.x, s.normal.y), 1.0, 1e-12);
    const double e = 2e-3;
    const fish::P2 out{s.surface.x + e * s.normal.x, s.surface.y + e * s.normal.y};
    const fish::P2 in{s.surface.x - e * s.normal.x, s.surface.y - e * s.normal.y};
    if (shape.half_thickness(s.s) > 2 * e) {
      EXPECT_TRUE(shape.inside(q, in)) << s.link << " " << s.s;
    }
    // The inner side of a bent joint lies inside the neighbouring link: only check the outside elsewhere.
    if (std::abs(s.s - 1.0 / 3) > 0.05 && std::abs(s.s - 2.0 / 3) > 0.05) {
      EXPECT_FALSE(shape.inside(q, out)) << s.link << " " << s.s;
      ++checked;
    }
  }
  EXPECT_GT(checked, 30);
  const auto m = shape.midline(q);
  ASSERT_EQ(m.size(), 4u);
  for (std::size_t k = 0; k + 1 < m.size();
       ++k)  // the midline between the nodes is inside (away from the tips)
    for (double a : {0.1, 0.5, 0.9})
      EXPECT_TRUE(shape.inside(q, {m[k].x + a * (m[k + 1].x - m[k].x), m[k].y + a * (m[k + 1].y - m[k].y)}));
  EXPECT_FALSE(shape.inside(q, {m[0].x - 0.01, m[0].y}));
}

