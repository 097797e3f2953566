// CMA-ES against known answers: the tutorial's constants worked out by hand, optima of test functions in the
// interior, in a box corner and across a periodic seam, and the determinism a resumed run relies on.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "cmaes.h"

using namespace fishrl;

namespace {

constexpr double kTwoPi = 6.283185307179586;
using Objective = std::function<double(const Eigen::VectorXd&)>;

CmaesBounds box(int n, double lo, double hi) {
  return {Eigen::VectorXd::Constant(n, lo), Eigen::VectorXd::Constant(n, hi), {}};
}

bool inside(const Eigen::VectorXd& x, const CmaesBounds& b) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const bool periodic = !b.periodic.empty() && b.periodic[i];
    if (!(x[i] >= b.lower[i]) || (periodic ? !(x[i] < b.upper[i]) : !(x[i] <= b.upper[i]))) return false;
  }
  return true;
}

struct RunResult {
  uint64_t evaluations_to_target = 0;  // 0: target not reached
  bool every_point_inside = true;
};

// Ask and tell until the strategy stops or the budget is spent, checking every asked point against the box.
RunResult minimise(Cmaes& es, const Objective& f, const CmaesBounds& b, uint64_t budget, double target = -1) {
  RunResult r;
  while (!es.stopped() && es.evaluations() < budget) {
    const auto points = es.ask();
    std::vector<double> values;
    for (const auto& x : points) {
      r.every_point_inside = r.every_point_inside && inside(x, b);
      values.push_back(f(x));
    }
    es.tell(values);
    if (r.evaluations_to_target == 0 && es.best().f < target) r.evaluations_to_target = es.best().evaluation;
  }
  return r;
}

bool identical(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && (a.array() == b.array()).all();
}

bool identical(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k)
    if (!identical(a[k], b[k])) return false;
  return true;
}

double circular_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), kTwoPi);
  return std::min(d, kTwoPi - d);
}

Eigen::VectorXd sphere_optimum() {
  Eigen::VectorXd x(9);
  x << 0.31, -1.2, 2.05, 0.77, -0.4, 1.5, -2.3, 0.0, 1.1;
  return x;
}

double sphere(const Eigen::VectorXd& x) { return (x - sphere_optimum()).squaredNorm(); }

}  // namespace

TEST(CmaesParameters, TutorialDefaultsForNineParameters) {
  // By hand from Table 1: w'_i = ln 5.5 - ln i, mu_eff = (sum_1^5 w')^2 / sum_1^5 w'^2 = 3.16730.
  const CmaesParameters p = cmaes_parameters(9, 0);
  EXPECT_EQ(p.lambda, 10);  // 4 + floor(3 ln 9) = 4 + floor(6.59)
  EXPECT_EQ(p.mu, 5);
  EXPECT_NEAR(p.mu_eff, 3.1672993, 1e-6);
  EXPECT_NEAR(p.c_sigma, 0.3009966, 1e-6);  // 5.16730 / 17.16730
  EXPECT_NEAR(p.d_sigma, 1.3009966, 1e-6);  // sqrt(2.1673 / 10) < 1: only 1 + c_sigma
  EXPECT_NEAR(p.c_c, 0.3175694, 1e-6);
  EXPECT_NEAR(p.c_1, 0.0183054, 1e-6);  // 2 / (10.3^2 + 3.16730)
  EXPECT_NEAR(p.c_mu, 0.0238875, 1e-6);
  EXPECT_NEAR(p.chi_n, 2.9184303, 1e-6);
  ASSERT_EQ(p.weights.size(), 10u);
  EXPECT_NEAR(p.weights[0], 0.4562726, 1e-6);
  EXPECT_NEAR(p.weights[4], 0.0255096, 1e-6);
  EXPECT_NEAR(p.weights[9], -0.5888807, 1e-6);
  double positive = 0, all = 0;
  for (double w : p.weights) positive += std::max(w, 0.0), all += w;
  EXPECT_NEAR(positive, 1, 1e-15);
  // alpha_mu^- = 1 + c_1 / c_mu is the smallest of the three limits here: C does not decay.
  EXPECT_NEAR(p.c_1 + p.c_mu * all, 0, 1e-15);

  Cmaes es(Eigen::VectorXd::Constant(9, 0.5), box(9, 0, 1), {});
  EXPECT_EQ(es.lambda(), 10);
  EXPECT_EQ(es.ask().size(), 10u);
  EXPECT_EQ(cmaes_parameters(2, 0).lambda, 6);
  EXPECT_EQ(cmaes_parameters(9, 7).lambda, 7);
}

TEST(Cmaes, SphereConvergesToTheOptimum) {
  // In [-3, 3]^9 (so one normalised unit is 6) from a corner-ward start. TolFun stops the run once the
  // values of 37 generations' bests and of a whole generation lie within 1e-12: on the sphere a
  // generation's spread is of the order of its values, so f ~ 1e-12 and ||x - x*|| ~ 1e-6 then; 1e-5 is
  // that with a margin.
  const CmaesBounds b = box(9, -3, 3);
  Cmaes es(Eigen::VectorXd::Constant(9, -2.5), b, {.sigma0 = 0.3, .seed = 7});
  const RunResult r = minimise(es, sphere, b, 20000, 1e-10);
  EXPECT_EQ(es.stop_reason(), CmaesStop::kTolFun) << cmaes_stop_name(es.stop_reason());
  EXPECT_TRUE(r.every_point_inside);
  EXPECT_LT(es.best().f, 1e-12);
  EXPECT_LT((es.best().x - sphere_optimum()).norm(), 1e-5);
  EXPECT_LT((es.mean() - sphere_optimum()).norm(), 1e-5);
  // Linear convergence: from f(x0) = 80.6 to 1e-10 is 13.6 e-folds of ||x - x*||. Measured over seeds
  // 1..50: 1588..2141 evaluations (1800 median), ~ 0.075 e-folds a generation. 3000 is that with a margin.
  ASSERT_GT(r.evaluations_to_target, 0u);
  EXPECT_LT(r.evaluations_to_target, 3000u);
  RecordProperty("evaluations_to_1e-10", std::to_string(r.evaluations_to_target));
  RecordProperty("evaluations_to_stop", std::to_string(es.evaluations()));
}

TEST(Cmaes, EllipsoidNeedsTheCovariance) {
  // A shifted, axis-scaled ellipsoid with condition 1e6: f = sum 10^(6 i / 8) (x_i - x*_i)^2. The step size
  // alone cannot solve it: C must learn the axes' scales. A generation moves C by about c_1 + c_mu = 0.042
  // of itself, i.e. ~ 0.042 e-folds of an axis ratio, and the ratio to learn is ln 1e6 = 13.8 e-folds:
  // ~ 330 generations, 3300 evaluations, while the sphere-like convergence runs alongside. Measured over
  // seeds 1..50: 2769..3781 evaluations to f < 1e-6 (3214 median). The budget is twice the estimate.
  const auto ellipsoid = [](const Eigen::VectorXd& x) {
    double f = 0;
    for (int i = 0; i < 9; ++i) f += std::pow(10.0, 6.0 * i / 8) * std::pow(x[i] - sphere_optimum()[i], 2);
    return f;
  };
  const CmaesBounds b = box(9, -3, 3);
  Cmaes es(Eigen::VectorXd::Zero(9), b, {.sigma0 = 0.2, .seed = 11});
  const RunResult r = minimise(es, ellipsoid, b, 6600, 1e-6);
  EXPECT_TRUE(r.every_point_inside);
  ASSERT_GT(r.evaluations_to_target, 0u) << "best f " << es.best().f;
  RecordProperty("evaluations_to_1e-6", std::to_string(r.evaluations_to_target));
}

TEST(Cmaes, RosenbrockReachesItsGlobalOptimum) {
  // f = sum_{i<9} 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2, optimum (1, ..., 1) with f = 0; from 0 in
  // [-2, 2]^9, sigma0 0.1 (0.4 in user units). C has to turn along the curved valley all the way, the
  // ellipsoid's learning time again and more: the budget is 10^4 evaluations. Measured over seeds 1..50:
  // 49 reach f < 1e-6, in 3511..4771 evaluations (4041 median); the other ends in the local minimum near
  // x_1 = -1 that Rosenbrock has from n = 4 on. So of ten seeds, at least eight must reach it.
  const auto rosenbrock = [](const Eigen::VectorXd& x) {
    double f = 0;
    for (int i = 0; i + 1 < 9; ++i) f += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
    return f;
  };
  const CmaesBounds b = box(9, -2, 2);
  int reached = 0;
  std::string evaluations;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    Cmaes es(Eigen::VectorXd::Zero(9), b, {.sigma0 = 0.1, .seed = seed});
    const RunResult r = minimise(es, rosenbrock, b, 10000, 1e-6);
    EXPECT_TRUE(r.every_point_inside);
    reached += r.evaluations_to_target > 0;
    evaluations += std::to_string(r.evaluations_to_target) + " ";
  }
  EXPECT_GE(reached, 8) << evaluations;
  RecordProperty("evaluations_to_1e-6", evaluations);
}

TEST(Cmaes, OptimumInABoxCorner) {
  // The unconstrained optimum c lies outside the box [0, 0.5]^9, beyond a corner; the constrained one is
  // the corner itself: 0 where c_i < 0, 0.5 where c_i > 0.5.
  Eigen::VectorXd c(9), corner(9);
  c << -0.2, 0.8, -0.1, 0.9, -0.3, 0.7, -0.05, 0.6, -1.0;
  for (int i = 0; i < 9; ++i) corner[i] = c[i] < 0 ? 0 : 0.5;
  const auto f = [&](const Eigen::VectorXd& x) { return (x - c).squaredNorm(); };
  const CmaesBounds b = box(9, 0, 0.5);
  Cmaes es(Eigen::VectorXd::Constant(9, 0.25), b, {.sigma0 = 0.2, .seed = 3});
  const RunResult r = minimise(es, f, b, 20000);
  EXPECT_TRUE(r.every_point_inside);
  // The reflection makes each bound a kink |g| in the genotype, so the values fall linearly with the step
  // size and TolX (sigma < 1e-12) comes first. Measured over seeds 1..50: 3600..4710 evaluations, the mean
  // and best within 3.1e-12 of the corner.
  EXPECT_EQ(es.stop_reason(), CmaesStop::kTolX) << cmaes_stop_name(es.stop_reason());
  EXPECT_LT((es.best().x - corner).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT((es.mean() - corner).lpNorm<Eigen::Infinity>(), 1e-9);
  RecordProperty("evaluations_to_stop", std::to_string(es.evaluations()));
}

TEST(Cmaes, GaitShapedSearchAcrossThePhaseSeam) {
  // The gait family's 9 axes: A1..A4 in [0, 0.6], omega in [1, 10], p1..p4 on [0, 2 pi). The optimum has
  // A1 on its lower bound and A4 on its upper one; p1 and p2 are reached from their starts the short way,
  // across 0 = 2 pi, p3 lies on the seam itself.
  Eigen::VectorXd lower(9), upper(9), opt(9), x0(9);
  lower << 0, 0, 0, 0, 1, 0, 0, 0, 0;
  upper << 0.6, 0.6, 0.6, 0.6, 10, kTwoPi, kTwoPi, kTwoPi, kTwoPi;
  opt << 0, 0.3, 0.45, 0.6, 6, 0.3, 5.5, 0, 3.5;
  x0 << 0.15, 0.15, 0.15, 0.15, 3, 4.5, 1.5, 4.0, 3.0;
  const CmaesBounds b{lower, upper, {false, false, false, false, false, true, true, true, true}};
  const auto f = [&](const Eigen::VectorXd& x) {
    double v = 0;
    for (int i = 0; i < 4; ++i) v += std::pow((x[i] - opt[i]) / 0.6, 2);
    v += std::pow((x[4] - opt[4]) / 9, 2);
    for (int i = 5; i < 9; ++i) v += 1 - std::cos(x[i] - opt[i]);
    return v;
  };
  Cmaes es(x0, b, {.sigma0 = 0.2, .seed = 5});
  // p1's mean starts at 4.5 and must reach 0.3 upwards through 2 pi (2.1 away), not down through (1, 4).
  bool p1_crossed_seam = false, p1_went_the_long_way = false;
  uint64_t evaluations_to_target = 0;
  bool every_point_inside = true;
  while (!es.stopped() && es.evaluations() < 20000) {
    const auto points = es.ask();
    std::vector<double> values;
    for (const auto& x : points) {
      every_point_inside = every_point_inside && inside(x, b);
      values.push_back(f(x));
    }
    es.tell(values);
    p1_crossed_seam = p1_crossed_seam || es.mean()[5] > 5.5;
    p1_went_the_long_way = p1_went_the_long_way || (es.mean()[5] > 1 && es.mean()[5] < 4);
    if (evaluations_to_target == 0 && es.best().f < 1e-10) evaluations_to_target = es.best().evaluation;
  }
  EXPECT_TRUE(every_point_inside);
  EXPECT_TRUE(p1_crossed_seam);
  EXPECT_FALSE(p1_went_the_long_way);
  ASSERT_GT(evaluations_to_target, 0u);
  const Eigen::VectorXd m = es.mean();
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(m[i], opt[i], 1e-6) << i;
  for (int i = 5; i < 9; ++i) {
    EXPECT_LT(circular_distance(m[i], opt[i]), 1e-6) << i;
    EXPECT_GE(m[i], 0);
    EXPECT_LT(m[i], kTwoPi);
  }
  RecordProperty("evaluations_to_1e-10", std::to_string(evaluations_to_target));
  RecordProperty("evaluations_to_stop", std::to_string(es.evaluations()));
}

TEST(Cmaes, SameSeedSameRunAndResumedRunContinuesIdentically) {
  const CmaesBounds b{Eigen::VectorXd::Constant(9, -3),
                      Eigen::VectorXd::Constant(9, 3),
                      {false, false, false, false, false, true, true, true, true}};
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(9, 1.0);
  const auto step = [](Cmaes& es) {
    const auto points = es.ask();
    std::vector<double> v;
    for (const auto& x : points) v.push_back(sphere(x));
    es.tell(v);
    return points;
  };
  Cmaes a(x0, b, {.seed = 42}), twin(x0, b, {.seed = 42}), other(x0, b, {.seed = 43});
  bool differs = false;
  for (int g = 0; g < 20; ++g) {
    const auto pa = step(a);
    EXPECT_TRUE(identical(pa, step(twin))) << g;
    differs = differs || !identical(pa, step(other));
  }
  EXPECT_TRUE(differs);  // the seed matters, so the equality above is not trivial

  // Restored between generations and in the middle of one (after ask(), before tell()).
  Cmaes restored = Cmaes::from_string(a.to_string());
  EXPECT_EQ(restored.to_string(), a.to_string());
  for (int g = 0; g < 10; ++g) EXPECT_TRUE(identical(step(a), step(restored))) << g;
  const auto pending = a.ask();
  Cmaes mid = Cmaes::from_string(a.to_string());
  EXPECT_TRUE(identical(mid.ask(), pending));
  EXPECT_TRUE(identical(a.ask(), pending));  // ask() again before tell(): the same points
  std::vector<double> v;
  for (const auto& x : pending) v.push_back(sphere(x));
  a.tell(v);
  mid.tell(v);
  for (int g = 0; g < 30; ++g) EXPECT_TRUE(identical(step(a), step(mid))) << g;
  EXPECT_EQ(a.sigma(), mid.sigma());
  EXPECT_TRUE(identical(a.mean(), mid.mean()));
  EXPECT_EQ(a.best().f, mid.best().f);
  EXPECT_EQ(a.best().evaluation, mid.best().evaluation);
  EXPECT_EQ(a.generation(), 61u);
  EXPECT_EQ(mid.to_string(), a.to_string());
}

TEST(Cmaes, NanRanksWorstAndAFailedRegionIsAvoided) {
  const CmaesBounds b = box(9, -3, 3);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(9, 1.5);
  // NaN ranks exactly like a value worse than every finite one (ties in ask() order): two twins told the
  // same values, one with NaN, the other with 1e300 in the same places, stay identical.
  Cmaes with_nan(x0, b, {.seed = 9}), with_large(x0, b, {.seed = 9});
  for (int g = 0; g < 15; ++g) {
    const auto points = with_nan.ask();
    ASSERT_TRUE(identical(points, with_large.ask()));
    std::vector<double> f_nan, f_large;
    for (size_t k = 0; k < points.size(); ++k) {
      const bool failed = (k + g) % 3 == 0;
      f_nan.push_back(failed ? std::nan("") : sphere(points[k]));
      f_large.push_back(failed ? 1e300 : sphere(points[k]));
    }
    with_nan.tell(f_nan);
    with_large.tell(f_large);
  }
  EXPECT_TRUE(identical(with_nan.mean(), with_large.mean()));
  EXPECT_EQ(with_nan.sigma(), with_large.sigma());

  // A whole generation of failures leaves a finite state and no best; the run then goes on to converge.
  Cmaes es(x0, b, {.seed = 10});
  for (int g = 0; g < 3; ++g) {
    es.ask();
    es.tell(std::vector<double>(es.lambda(), std::nan("")));
  }
  EXPECT_TRUE(es.mean().allFinite());
  EXPECT_TRUE(std::isfinite(es.sigma()));
  EXPECT_EQ(es.best().evaluation, 0u);
  EXPECT_EQ(es.best().f, std::numeric_limits<double>::infinity());

  // Simulations fail where x_0 > 0.35, just past the optimum's 0.31: the run converges from the side
  // that works and its best is never a failed point.
  const auto f = [](const Eigen::VectorXd& x) { return x[0] > 0.35 ? std::nan("") : sphere(x); };
  minimise(es, f, b, 20000);
  EXPECT_EQ(es.stop_reason(), CmaesStop::kTolFun) << cmaes_stop_name(es.stop_reason());
  EXPECT_LT((es.best().x - sphere_optimum()).norm(), 1e-5);
  EXPECT_LE(es.best().x[0], 0.35);
}

TEST(Cmaes, RejectsWhatDoesNotFit) {
  const CmaesBounds b = box(3, 0, 1);
  EXPECT_THROW(Cmaes(Eigen::VectorXd::Constant(3, 1.5), b, {}), std::invalid_argument);
  EXPECT_THROW(Cmaes(Eigen::VectorXd::Constant(2, 0.5), b, {}), std::invalid_argument);
  EXPECT_THROW(Cmaes(Eigen::VectorXd::Constant(3, 0.5), box(3, 1, 1), {}), std::invalid_argument);
  EXPECT_THROW(Cmaes(Eigen::VectorXd::Constant(3, 0.5), b, {.lambda = 1}), std::invalid_argument);
  EXPECT_THROW(Cmaes(Eigen::VectorXd::Constant(3, 0.5), b, {.sigma0 = 0}), std::invalid_argument);
  // A periodic coordinate outside its circle is wrapped, not rejected.
  Cmaes wrapped(Eigen::Vector3d(0.5, 0.5, 7.0),
                {b.lower, Eigen::Vector3d(1, 1, kTwoPi), {false, false, true}}, {});
  EXPECT_NEAR(wrapped.mean()[2], 7.0 - kTwoPi, 1e-12);

  Cmaes es(Eigen::VectorXd::Constant(3, 0.5), b, {});
  EXPECT_THROW(es.tell(std::vector<double>(es.lambda(), 1.0)), std::logic_error);  // no ask()
  es.ask();
  EXPECT_THROW(es.tell({1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(Cmaes::from_string("fishrl-cmaes 1\nn 3\n"), std::invalid_argument);
  std::string text = es.to_string();
  EXPECT_THROW(Cmaes::from_string(text + "extra"), std::invalid_argument);
  text.replace(text.find("sigma "), 6, "sigmo ");
  EXPECT_THROW(Cmaes::from_string(text), std::invalid_argument);
}

TEST(Cmaes, StartIndexIsTheLowestFiniteValue) {
  const double nan = std::nan("");
  EXPECT_EQ(cmaes_start_index({3.0, nan, 1.0, 1.0, -std::numeric_limits<double>::infinity()}), 2u);
  EXPECT_THROW(cmaes_start_index({nan, nan}), std::invalid_argument);
  EXPECT_THROW(cmaes_start_index({}), std::invalid_argument);
}
