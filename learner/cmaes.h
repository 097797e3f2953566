// CMA-ES, an ask/tell minimiser over a box with periodic axes, seeded and resumable bit for bit.
//
// The algorithm and its constants are those of Hansen, "The CMA Evolution Strategy: A Tutorial"
// (arXiv:1604.00772): Table 1's defaults with active (negative) weights, the update of its Appendix A and
// the stop rules of its B.3.
//
// Coordinates. The strategy works in normalised coordinates: parameter i maps [lower_i, upper_i] onto [0, 1],
// so one step size fits every axis. Its mean and samples live in all of R^n (the genotype) and a point is
// put into the box only when it is handed out (the phenotype):
//   - a bounded axis is reflected at 0 and 1 (a triangle wave of period 2): g in [0, 1] is itself, -0.1 and
//     1.9 are 0.1, and so on. Every asked point lies in the box, the distribution is never resampled or cut,
//     and the update sees the same genotypes it drew; an optimum on a bound is a kink |g| in the genotype,
//     which CMA-ES converges to like any other optimum.
//   - a periodic axis is wrapped: the phenotype is g mod 1, i.e. [lower_i, upper_i) with upper_i - lower_i
//     the period (2 pi for a phase).
// mean() and best() are phenotypes in user units; sigma() is the step size in normalised units.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace fishrl {

// Parameter i lies in [lower[i], upper[i]], or, when periodic[i], on the circle [lower[i], upper[i]).
// periodic may be empty (no periodic axis). Every axis needs lower < upper: leave fixed parameters out.
struct CmaesBounds {
  Eigen::VectorXd lower, upper;
  std::vector<bool> periodic;
};

struct CmaesOptions {
  int lambda = 0;       // population size; 0: the default 4 + floor(3 ln n) (10 for n = 9)
  double sigma0 = 0.2;  // initial step size, normalised units (each box is [0, 1])
  uint64_t seed = 1;
  // Stop rules (the tutorial's B.3), normalised units. TolX: sigma times every coordinate's standard
  // deviation and every component of p_c below tol_x. TolFun: the best values of the last 10 + ceil(30 n /
  // lambda) generations and all values of the latest one within tol_fun of each other.
  double tol_x = 1e-12;
  double tol_fun = 1e-12;
};

// The strategy's constants for dimension n and population size lambda: the tutorial's Table 1, active
// (negative) weights included.
//   w'_i    = ln((lambda + 1) / 2) - ln i,   mu = floor(lambda / 2),   mu_eff = (sum w'^+)^2 / sum (w'^+)^2
//   c_sigma = (mu_eff + 2) / (n + mu_eff + 5)
//   d_sigma = 1 + 2 max(0, sqrt((mu_eff - 1) / (n + 1)) - 1) + c_sigma
//   c_c     = (4 + mu_eff / n) / (n + 4 + 2 mu_eff / n)
//   c_1     = 2 / ((n + 1.3)^2 + mu_eff)
//   c_mu    = min(1 - c_1, 2 (mu_eff - 2 + 1 / mu_eff) / ((n + 2)^2 + mu_eff))
//   chi_n   = E||N(0, I)|| ~ sqrt(n) (1 - 1 / (4 n) + 1 / (21 n^2))
// Positive weights sum to 1; negative ones to -min(1 + c_1 / c_mu, 1 + 2 mu_eff^- / (mu_eff + 2),
// (1 - c_1 - c_mu) / (n c_mu)), which with the default lambda makes c_1 + c_mu sum(w) = 0 (C does not decay).
struct CmaesParameters {
  int lambda = 0, mu = 0;
  std::vector<double> weights;  // lambda of them, best first: mu positive, then zero or negative
  double mu_eff = 0, c_sigma = 0, d_sigma = 0, c_c = 0, c_1 = 0, c_mu = 0, chi_n = 0;
};
CmaesParameters cmaes_parameters(int n, int lambda);

enum class CmaesStop { kNone, kTolX, kTolFun, kConditionCov, kNoEffectAxis, kNoEffectCoord };
const char* cmaes_stop_name(CmaesStop s);  // "TolX", ...

struct CmaesBest {
  Eigen::VectorXd x;        // user units; x0 until a finite value has been told
  double f = 0;             // +infinity until a finite value has been told
  uint64_t evaluation = 0;  // 1-based count of the told values at which it was found; 0: none yet
};

// One run of CMA-ES that minimises f. Each generation: ask() for lambda points, evaluate them, tell() their
// values in the same order. ask() draws a new generation only after a tell(): asked again, it returns the
// pending points, so a run saved with to_string() between ask() and tell() resumes at the same points.
// A value NaN (a failed evaluation) ranks worst, after +infinity; equal values rank in ask() order.
// The stop rules are advice: ask() and tell() go on working after stopped().
class Cmaes {
 public:
  // x0 in user units; a bounded coordinate must lie in its box, a periodic one is wrapped.
  // Throws std::invalid_argument on bounds, x0 or options that do not fit.
  Cmaes(const Eigen::VectorXd& x0, CmaesBounds bounds, CmaesOptions options);

  std::vector<Eigen::VectorXd> ask();
  // f[k] is the value of the k-th point of the last ask(). Throws std::logic_error without a pending ask()
  // and std::invalid_argument unless f has lambda values. Updates the mean, the paths, C and sigma in the
  // tutorial's order (its Appendix A), then C's eigendecomposition and the stop rules.
  void tell(const std::vector<double>& f);

  int dimension() const { return int(mean_.size()); }
  int lambda() const { return params_.lambda; }
  const CmaesParameters& parameters() const { return params_; }
  uint64_t generation() const { return generation_; }    // tell()s so far
  uint64_t evaluations() const { return evaluations_; }  // values told so far
  const CmaesBest& best() const { return best_; }
  Eigen::VectorXd mean() const { return to_user(mean_); }
  double sigma() const { return sigma_; }
  CmaesStop stop_reason() const { return stop_; }
  bool stopped() const { return stop_ != CmaesStop::kNone; }

  // The whole state as text (doubles as exact hex floats, the generator's state as its standard text form);
  // from_string(to_string()) continues bit-identically on the same build. Throws std::invalid_argument on
  // text it cannot read.
  std::string to_string() const;
  static Cmaes from_string(const std::string& text);

 private:
  Cmaes() = default;
  Eigen::VectorXd to_user(const Eigen::VectorXd& genotype) const;
  Eigen::MatrixXd genotypes() const;  // the pending generation, one column per point
  void decompose();
  CmaesStop check_stop(const std::vector<double>& sorted_f) const;

  CmaesBounds bounds_;
  CmaesOptions options_;
  CmaesParameters params_;
  std::mt19937_64 rng_;
  Eigen::VectorXd mean_;  // genotype, normalised
  double sigma_ = 0;
  Eigen::MatrixXd C_;
  Eigen::MatrixXd B_;  // C = B diag(D)^2 B^T, recomputed from C after each change
  Eigen::VectorXd D_;
  Eigen::VectorXd p_sigma_, p_c_;
  Eigen::MatrixXd z_;  // the pending generation's N(0, I) draws (n x lambda); no columns when none is pending
  uint64_t generation_ = 0, evaluations_ = 0;
  CmaesBest best_;
  std::vector<double> best_history_;  // each generation's best value, the last 10 + ceil(30 n / lambda)
  CmaesStop stop_ = CmaesStop::kNone;
};

// The start of a run from an earlier sample (the best Sobol point, say): the index of the lowest finite value
// in f, the first on ties. Throws std::invalid_argument when no value is finite.
size_t cmaes_start_index(const std::vector<double>& f);

}  // namespace fishrl
