// The gait search's optimiser stage (learner/gait_optimiser.h) on a made-up fitness, without sockets: it
// converges on a known optimum (a phase optimum beside the circle's wrap, an amplitude on its bound); its
// candidates depend on the results, not on the order they arrive in; replaying gaits.csv's rows rebuilds the
// state bit for bit, and rows of another optimiser are refused; the budget's last generation runs only what
// is left; fixed parameters stay out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "config_load.h"
#include "gait_optimiser.h"

using namespace fishrl;

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// Head and heave fixed, trunk amplitude fixed at 0.01; free: the tail's amplitude, omega, the tail's phase
// (the whole circle) and the trunk's phase on a range narrower than the circle.
std::string config(uint32_t budget, uint32_t lambda, uint64_t seed = 1, const std::string& extra = "") {
  return "env { fish {} } job { mode: GAITS gait_search { method: SOBOL samples: 16 "
         "amplitude { min: 0 max: 0 } amplitude { min: 0.01 max: 0.01 } amplitude { min: 0 max: 0.03 } "
         "amplitude { min: 0 max: 0 } omega { min: 6 max: 18 } "
         "phase { min: 0 max: 0 } phase { min: -1 max: 1 } phase { min: 0 max: 6.2832 } phase { min: 0 max: "
         "0 } "
         "optimiser { budget: " +
         std::to_string(budget) + " lambda: " + std::to_string(lambda) + " seed: " + std::to_string(seed) +
         " " + extra + " } } }";
}

GaitSearch search(uint32_t budget, uint32_t lambda, uint64_t seed = 1, const std::string& extra = "") {
  return parse_config_text(config(budget, lambda, seed, extra), "opt.pbtxt").job().gait_search();
}

// The optimum: A3 on its upper bound 0.03, omega 11, p3 = 6.1 (beside the wrap at 2 pi), p2 = 0.4.
double fake_return(const Gait& g) {
  const double a = (g.amplitude[2] - 0.03) / 0.03, w = (g.omega - 11) / 12;
  return 100 - 40 * a * a - 30 * w * w - 10 * (1 - std::cos(g.phase[2] - 6.1)) -
         10 * (1 - std::cos(g.phase[1] - 0.4));
}

GaitResult result(const Gait& g, const std::string& stage, int line = 0) {
  GaitResult r;
  r.gait = g;
  r.ret = fake_return(g);
  r.ct = r.eta = 0.1;
  r.steps = 200;
  r.stage = stage;
  r.line = line;
  return r;
}

// The first stage's gaits and their results, and the optimiser from its best.
struct Search {
  GaitList list;
  std::vector<GaitResult> first;
  GaitOptimiser opt;
};

Search start(const GaitSearch& s) {
  GaitList list = gait_list(s);
  std::vector<GaitResult> first;
  for (const auto& g : list.gaits) first.push_back(result(g, "sobol"));
  std::vector<const GaitResult*> ptrs;
  for (const auto& r : first) ptrs.push_back(&r);
  const GaitResult* best = optimiser_start(ptrs);
  EXPECT_NE(best, nullptr);
  const uint64_t listed = list.listed;
  return Search{std::move(list), first, GaitOptimiser(s, listed, best->gait)};
}

// Runs the current generation in the given slot order; returns its rows (with their stage).
std::vector<GaitResult> run_generation(GaitOptimiser& o, std::vector<size_t> order = {}) {
  if (order.empty())
    for (size_t k = 0; k < o.candidates().size(); ++k) order.push_back(k);
  std::vector<GaitResult> rows;
  const auto cands = o.candidates();
  const std::string stage = o.stage();
  for (size_t k : order) {
    rows.push_back(result(cands[k], stage));
    o.add(k, rows.back());
  }
  return rows;
}

double circular_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), kTwoPi);
  return std::min(d, kTwoPi - d);
}

}  // namespace

TEST(GaitOptimiser, ConvergesOnAKnownOptimumInsideTheBoxes) {
  Search run = start(search(600, 8));
  GaitOptimiser& o = run.opt;
  EXPECT_EQ(o.dimension(), 4);
  EXPECT_EQ(o.free_names(), "A3 omega p2 p3");
  double best = -1e300;
  Gait best_gait;
  uint64_t index = run.list.listed;
  while (!o.done()) {
    for (const auto& g : o.candidates()) {
      EXPECT_EQ(g.index, index++);  // after the first stage's, one by one in ask order
      EXPECT_EQ(g.amplitude[0], 0.0);
      EXPECT_EQ(g.amplitude[1], 0.01);  // fixed parameters keep their value
      EXPECT_EQ(g.amplitude[3], 0.0);
      EXPECT_GE(g.amplitude[2], 0.0);
      EXPECT_LE(g.amplitude[2], 0.03);
      EXPECT_GE(g.omega, 6.0);
      EXPECT_LE(g.omega, 18.0);
      EXPECT_GE(g.phase[2], 0.0);
      EXPECT_LT(g.phase[2], kTwoPi);
      // p2 in [-1, 1], written canonically in [0, 2 pi).
      EXPECT_TRUE(g.phase[1] <= 1 + 1e-12 || g.phase[1] >= kTwoPi - 1 - 1e-12) << g.phase[1];
      if (fake_return(g) > best) best = fake_return(g), best_gait = g;
    }
    run_generation(o);
  }
  EXPECT_TRUE(o.evaluations() == 600 || o.stop_reason() != CmaesStop::kNone) << o.evaluations();
  EXPECT_GT(best, 100 - 1e-4);
  EXPECT_NEAR(best_gait.amplitude[2], 0.03, 1e-4);  // on the bound
  EXPECT_NEAR(best_gait.omega, 11, 0.02);
  EXPECT_LT(circular_distance(best_gait.phase[2], 6.1), 0.01);  // across the wrap
  EXPECT_LT(circular_distance(best_gait.phase[1], 0.4), 0.01);
  // The first stage's best was far from it: the optimiser is what found it.
  double first_best = -1e300;
  for (const auto& r : run.first) first_best = std::max(first_best, r.ret);
  EXPECT_LT(first_best, best - 1);
}

TEST(GaitOptimiser, CandidatesDoNotDependOnTheOrderResultsArriveIn) {
  const GaitSearch s = search(40, 6);
  Search a = start(s), b = start(s);
  std::mt19937 shuffle(7);
  while (!a.opt.done()) {
    ASSERT_FALSE(b.opt.done());
    ASSERT_EQ(a.opt.candidates().size(), b.opt.candidates().size());
    for (size_t k = 0; k < a.opt.candidates().size(); ++k) {
      EXPECT_EQ(a.opt.candidates()[k].index, b.opt.candidates()[k].index);
      EXPECT_TRUE(a.opt.candidates()[k].same_parameters(b.opt.candidates()[k]));
    }
    std::vector<size_t> order(b.opt.candidates().size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::shuffle(order.begin(), order.end(), shuffle);
    run_generation(a.opt);
    run_generation(b.opt, order);
    EXPECT_EQ(a.opt.cmaes().to_string(), b.opt.cmaes().to_string());
  }
  EXPECT_TRUE(b.opt.done());
}

TEST(GaitOptimiser, ReplayingTheRowsRebuildsTheStateAndContinuesIdentically) {
  const GaitSearch s = search(40, 6);
  Search a = start(s);
  std::vector<GaitResult> rows;
  for (int g = 0; g < 3; ++g)
    for (auto& r : run_generation(a.opt)) rows.push_back(r);
  // Half of generation 4, as a killed search leaves it; arrival order is not slot order.
  const auto cands = a.opt.candidates();
  for (size_t k : {4u, 1u, 2u}) {
    rows.push_back(result(cands[k], a.opt.stage()));
    a.opt.add(k, rows.back());
  }
  for (size_t i = 0; i < rows.size(); ++i) rows[i].line = int(i) + 2;
  std::reverse(rows.begin(), rows.end());  // gaits.csv in any order
  std::vector<const GaitResult*> ptrs;
  for (const auto& r : rows) ptrs.push_back(&r);

  Search b = start(s);
  EXPECT_EQ(b.opt.replay(ptrs, "gaits.csv"), rows.size());
  EXPECT_EQ(b.opt.generation(), 4u);
  EXPECT_EQ(b.opt.stage(), "cmaes 4");
  EXPECT_EQ(b.opt.evaluations(), a.opt.evaluations());
  EXPECT_EQ(b.opt.cmaes().to_string(), a.opt.cmaes().to_string());
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(b.opt.has_result(k), a.opt.has_result(k)) << k;
    EXPECT_TRUE(b.opt.candidates()[k].same_parameters(a.opt.candidates()[k]));
  }
  // The rest of generation 4, then to the end: the same gaits.
  for (size_t k : {0u, 3u, 5u}) {
    a.opt.add(k, result(a.opt.candidates()[k], a.opt.stage()));
    b.opt.add(k, result(b.opt.candidates()[k], b.opt.stage()));
  }
  while (!a.opt.done()) {
    ASSERT_EQ(a.opt.candidates().size(), b.opt.candidates().size());
    for (size_t k = 0; k < a.opt.candidates().size(); ++k)
      EXPECT_TRUE(a.opt.candidates()[k].same_parameters(b.opt.candidates()[k]));
    run_generation(a.opt);
    run_generation(b.opt);
  }
  EXPECT_TRUE(b.opt.done());
  EXPECT_EQ(b.opt.cmaes().to_string(), a.opt.cmaes().to_string());
}

TEST(GaitOptimiser, RowsOfAnotherOptimiserAreRefusedWithTheRow) {
  Search a = start(search(40, 6, 1));
  std::vector<GaitResult> rows = run_generation(a.opt);
  for (size_t i = 0; i < rows.size(); ++i) rows[i].line = int(i) + 20;
  std::vector<const GaitResult*> ptrs;
  for (const auto& r : rows) ptrs.push_back(&r);
  // Another seed draws other candidates for the same indices.
  Search other = start(search(40, 6, 2));
  try {
    other.opt.replay(ptrs, "run/gaits.csv");
    FAIL() << "rows of another seed accepted";
  } catch (const GaitsCsvError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("run/gaits.csv:20: gait 16 (cmaes 1) was A="), std::string::npos) << m;
    EXPECT_NE(m.find("but the optimiser now gives"), std::string::npos) << m;
    EXPECT_NE(m.find("delete the rows of stage 'cmaes ...'"), std::string::npos) << m;
  }
  // A budget that ends before those rows: the first generation's 6 rows under a budget of 6 are fine, with
  // 12 rows (two generations) the second is beyond it.
  Search small = start(search(6, 6, 1));
  EXPECT_EQ(small.opt.replay(ptrs, "run/gaits.csv"), 6u);
  EXPECT_TRUE(small.opt.done());
  Search a2 = start(search(40, 6, 1));
  run_generation(a2.opt);
  auto more = run_generation(a2.opt);
  for (size_t i = 0; i < more.size(); ++i) more[i].line = int(i) + 30;
  std::vector<const GaitResult*> twelve = ptrs;
  for (const auto& r : more) twelve.push_back(&r);
  Search six = start(search(6, 6, 1));
  try {
    six.opt.replay(twelve, "run/gaits.csv");
    FAIL() << "rows beyond the budget accepted";
  } catch (const GaitsCsvError& e) {
    EXPECT_NE(std::string(e.what()).find("run/gaits.csv:30: gait 22 (cmaes 2) is not a candidate"),
              std::string::npos)
        << e.what();
  }
}

TEST(GaitOptimiser, TheBudgetsLastGenerationRunsOnlyWhatIsLeftAndIsNotTold) {
  Search run = start(search(10, 4));
  std::vector<size_t> sizes;
  while (!run.opt.done()) {
    sizes.push_back(run.opt.candidates().size());
    run_generation(run.opt);
  }
  EXPECT_EQ(sizes, (std::vector<size_t>{4, 4, 2}));
  EXPECT_EQ(run.opt.evaluations(), 10u);
  EXPECT_EQ(run.opt.generation(), 3u);
  EXPECT_EQ(run.opt.cmaes().generation(), 2u);  // the partial one ends the stage
}

TEST(GaitOptimiser, OnlyAGaitThatSwamToTheTimeLimitHasAFitness) {
  GaitResult r;
  r.ret = 12.5;
  EXPECT_EQ(optimiser_fitness(r), -12.5);
  r.early_stop = "link 3 angle beyond limit";
  EXPECT_TRUE(std::isnan(optimiser_fitness(r)));
  r.early_stop = "abandoned: worker error";
  r.ret = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(optimiser_fitness(r)));
  // The start is the best full-length gait, not a better early-stopped one.
  GaitResult a, b, c;
  a.ret = 5, b.ret = 9, c.ret = 50, c.early_stop = "y beyond limit";
  a.gait.index = 0, b.gait.index = 1, c.gait.index = 2;
  EXPECT_EQ(optimiser_start({&a, nullptr, &c, &b}), &b);
  EXPECT_EQ(optimiser_start({&c}), nullptr);
  // Early stops in a generation rank last and the run goes on.
  Search run = start(search(12, 4));
  const auto cands = run.opt.candidates();
  for (size_t k = 0; k < cands.size(); ++k) {
    GaitResult g = result(cands[k], run.opt.stage());
    if (k % 2) g.early_stop = "stopped";
    run.opt.add(k, g);
  }
  EXPECT_EQ(run.opt.generation(), 2u);
  EXPECT_FALSE(run.opt.done());
}

TEST(GaitOptimiser, AGaitGivenTwiceIsAnError) {
  Search run = start(search(12, 4));
  const Gait g = run.opt.candidates()[0];
  run.opt.add(0, result(g, run.opt.stage()));
  EXPECT_THROW(run.opt.add(0, result(g, run.opt.stage())), std::logic_error);
  EXPECT_THROW(run.opt.add(4, result(g, run.opt.stage())), std::logic_error);
}
