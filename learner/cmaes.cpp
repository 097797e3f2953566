#include "cmaes.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace fishrl {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxCondition = 1e14;  // the tutorial's ConditionCov

// A uniform double in [0, 1) from the top 53 bits, and a Box-Muller pair of standard normals. Both are ours,
// not <random>'s distributions, whose algorithms the standard leaves to the library: a seed gives the same
// draws on every build that has the same libm.
double uniform(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

std::pair<double, double> normal_pair(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform(rng);  // (0, 1]: log is finite
  const double u2 = uniform(rng);
  const double r = std::sqrt(-2.0 * std::log(u1));
  return {r * std::cos(2 * kPi * u2), r * std::sin(2 * kPi * u2)};
}

// The genotype coordinate g as a point of [0, 1]: reflected at 0 and 1, or wrapped onto [0, 1) when periodic.
double to_unit(double g, bool periodic) {
  if (periodic) {
    const double u = g - std::floor(g);
    return u < 1 ? u : 0;  // g = -1e-20 gives 1 - 1e-20, which rounds to 1
  }
  const double r = g - 2 * std::floor(g / 2);  // [0, 2]
  return r <= 1 ? r : 2 - r;
}

// TolFun's look-back: the best values of the last 10 + ceil(30 n / lambda) generations.
size_t history_window(Eigen::Index n, int lambda) {
  return 10 + size_t(std::ceil(30.0 * double(n) / lambda));
}

// NaN ranks after everything, +infinity included; a strict weak order, so stable_sort keeps ties in order.
bool better(double a, double b) {
  if (std::isnan(a)) return false;
  if (std::isnan(b)) return true;
  return a < b;
}

std::string hex(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::hex);
  return std::string(buf, r.ptr);
}

void write(std::ostream& out, const char* key, const double* v, Eigen::Index count) {
  out << key;
  for (Eigen::Index i = 0; i < count; ++i) out << ' ' << hex(v[i]);
  out << '\n';
}

// The state text, read back key by key in the order to_string() writes it.
class StateReader {
 public:
  explicit StateReader(const std::string& text) : in_(text) {}

  void expect(const char* key) {
    std::string k;
    if (!(in_ >> k) || k != key) fail(std::string("expected '") + key + "', found '" + k + "'");
  }
  uint64_t count() {
    uint64_t v;
    if (!(in_ >> v)) fail("expected a count");
    return v;
  }
  double real() {
    std::string t;
    in_ >> t;
    double v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::hex);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size()) fail("bad number '" + t + "'");
    return v;
  }
  void reals(const char* key, double* v, Eigen::Index n) {
    expect(key);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = real();
  }
  std::istream& stream() { return in_; }
  [[noreturn]] static void fail(const std::string& why) {
    throw std::invalid_argument("Cmaes::from_string: " + why);
  }

 private:
  std::istringstream in_;
};

}  // namespace

CmaesParameters cmaes_parameters(int n, int lambda) {
  if (n < 1) throw std::invalid_argument("CMA-ES needs at least one dimension");
  if (lambda == 0) lambda = 4 + int(std::floor(3 * std::log(double(n))));
  if (lambda < 2) throw std::invalid_argument("CMA-ES needs lambda >= 2, got " + std::to_string(lambda));
  CmaesParameters p;
  p.lambda = lambda;
  p.mu = lambda / 2;
  std::vector<double> raw(lambda);
  for (int i = 0; i < lambda; ++i) raw[i] = std::log((lambda + 1) / 2.0) - std::log(i + 1.0);
  double pos = 0, pos2 = 0, neg = 0, neg2 = 0;  // sums of the positive and negative w' and their squares
  for (double w : raw) {
    if (w > 0) pos += w, pos2 += w * w;
    if (w < 0) neg += w, neg2 += w * w;
  }
  p.mu_eff = pos * pos / pos2;
  const double mu_eff_minus = neg * neg / neg2;  // lambda >= 2 has a negative w'

  const double dn = n;
  p.c_sigma = (p.mu_eff + 2) / (dn + p.mu_eff + 5);
  p.d_sigma = 1 + 2 * std::max(0.0, std::sqrt((p.mu_eff - 1) / (dn + 1)) - 1) + p.c_sigma;
  p.c_c = (4 + p.mu_eff / dn) / (dn + 4 + 2 * p.mu_eff / dn);
  p.c_1 = 2 / ((dn + 1.3) * (dn + 1.3) + p.mu_eff);
  p.c_mu = std::min(1 - p.c_1, 2 * (p.mu_eff - 2 + 1 / p.mu_eff) / ((dn + 2) * (dn + 2) + p.mu_eff));
  p.chi_n = std::sqrt(dn) * (1 - 1 / (4 * dn) + 1 / (21 * dn * dn));

  // The negative weights' total: no decay of C (alpha_mu^-), no more weight than mu_eff^- justifies
  // (alpha_mu_eff^-), and C stays positive definite (alpha_posdef^-).
  const double alpha_minus = std::min(
      {1 + p.c_1 / p.c_mu, 1 + 2 * mu_eff_minus / (p.mu_eff + 2), (1 - p.c_1 - p.c_mu) / (dn * p.c_mu)});
  p.weights.resize(lambda);
  for (int i = 0; i < lambda; ++i) p.weights[i] = raw[i] >= 0 ? raw[i] / pos : alpha_minus * raw[i] / -neg;
  return p;
}

const char* cmaes_stop_name(CmaesStop s) {
  switch (s) {
    case CmaesStop::kNone:
      return "none";
    case CmaesStop::kTolX:
      return "TolX";
    case CmaesStop::kTolFun:
      return "TolFun";
    case CmaesStop::kConditionCov:
      return "ConditionCov";
    case CmaesStop::kNoEffectAxis:
      return "NoEffectAxis";
    case CmaesStop::kNoEffectCoord:
      return "NoEffectCoord";
  }
  return "?";
}

Cmaes::Cmaes(const Eigen::VectorXd& x0, CmaesBounds bounds, CmaesOptions options)
    : bounds_(std::move(bounds)), options_(options) {
  const Eigen::Index n = bounds_.lower.size();
  if (n < 1 || bounds_.upper.size() != n)
    throw std::invalid_argument("CmaesBounds: lower and upper need the same, non-zero size");
  if (bounds_.periodic.empty()) bounds_.periodic.assign(n, false);
  if (Eigen::Index(bounds_.periodic.size()) != n)
    throw std::invalid_argument("CmaesBounds: periodic needs one flag per parameter");
  if (x0.size() != n) throw std::invalid_argument("Cmaes: x0 has the wrong size");
  if (!(options_.sigma0 > 0) || !std::isfinite(options_.sigma0))
    throw std::invalid_argument("Cmaes: sigma0 must be positive");
  mean_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double lo = bounds_.lower[i], hi = bounds_.upper[i];
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
      throw std::invalid_argument("CmaesBounds: parameter " + std::to_string(i) + " needs lower < upper");
    if (!std::isfinite(x0[i]) || (!bounds_.periodic[i] && (x0[i] < lo || x0[i] > hi)))
      throw std::invalid_argument("Cmaes: x0[" + std::to_string(i) + "] is outside its box");
    mean_[i] = (x0[i] - lo) / (hi - lo);
  }
  params_ = cmaes_parameters(int(n), options_.lambda);
  options_.lambda = params_.lambda;
  rng_.seed(options_.seed);
  sigma_ = options_.sigma0;
  C_ = Eigen::MatrixXd::Identity(n, n);
  decompose();
  p_sigma_ = Eigen::VectorXd::Zero(n);
  p_c_ = Eigen::VectorXd::Zero(n);
  best_ = {to_user(mean_), std::numeric_limits<double>::infinity(), 0};
}

Eigen::VectorXd Cmaes::to_user(const Eigen::VectorXd& genotype) const {
  Eigen::VectorXd x(genotype.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double lo = bounds_.lower[i], hi = bounds_.upper[i];
    const double v = lo + to_unit(genotype[i], bounds_.periodic[i]) * (hi - lo);
    // Rounding can land lo + 1 * (hi - lo) beside hi: keep the box closed and the circle half-open.
    x[i] = bounds_.periodic[i] ? (v < hi ? v : lo) : std::clamp(v, lo, hi);
  }
  return x;
}

Eigen::MatrixXd Cmaes::genotypes() const { return (sigma_ * (B_ * D_.asDiagonal() * z_)).colwise() + mean_; }

std::vector<Eigen::VectorXd> Cmaes::ask() {
  if (z_.cols() == 0) {
    z_.resize(dimension(), lambda());
    double* z = z_.data();
    const Eigen::Index count = z_.size();
    for (Eigen::Index i = 0; i < count; i += 2) {
      const auto [a, b] = normal_pair(rng_);
      z[i] = a;
      if (i + 1 < count) z[i + 1] = b;
    }
  }
  const Eigen::MatrixXd g = genotypes();
  std::vector<Eigen::VectorXd> points;
  points.reserve(lambda());
  for (int k = 0; k < lambda(); ++k) points.push_back(to_user(g.col(k)));
  return points;
}

void Cmaes::tell(const std::vector<double>& f) {
  if (z_.cols() == 0) throw std::logic_error("Cmaes::tell without a pending ask()");
  if (int(f.size()) != lambda())
    throw std::invalid_argument("Cmaes::tell needs " + std::to_string(lambda()) + " values, got " +
                                std::to_string(f.size()));
  const int n = dimension(), lam = lambda(), mu = params_.mu;
  const CmaesParameters& p = params_;

  std::vector<int> order(lam);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return better(f[a], f[b]); });
  const Eigen::MatrixXd g = genotypes();
  for (int k = 0; k < lam; ++k)
    if (better(f[k], best_.f)) best_ = {to_user(g.col(k)), f[k], evaluations_ + k + 1};
  evaluations_ += lam;

  // y = B D z ~ N(0, C) is the step before sigma, and B z = C^{-1/2} y.
  Eigen::MatrixXd z(n, lam), y(n, lam);
  for (int i = 0; i < lam; ++i) z.col(i) = z_.col(order[i]);
  y = B_ * D_.asDiagonal() * z;
  Eigen::VectorXd y_w = Eigen::VectorXd::Zero(n), z_w = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < mu; ++i) y_w += p.weights[i] * y.col(i), z_w += p.weights[i] * z.col(i);

  mean_ += sigma_ * y_w;  // c_m = 1

  p_sigma_ = (1 - p.c_sigma) * p_sigma_ + std::sqrt(p.c_sigma * (2 - p.c_sigma) * p.mu_eff) * (B_ * z_w);
  // While sigma is far too small (p_sigma long, as on a linear slope) p_c would stretch C faster than sigma
  // can grow: h_sigma stalls p_c then, and delta_h below puts back the variance the stalled path leaves
  // out. The square root allows for p_sigma's shorter expected length in the first generations.
  const double ps_norm = p_sigma_.norm();
  const bool h_sigma = ps_norm / std::sqrt(1 - std::pow(1 - p.c_sigma, 2.0 * double(generation_ + 1))) <
                       (1.4 + 2.0 / (n + 1)) * p.chi_n;
  p_c_ = (1 - p.c_c) * p_c_;
  if (h_sigma) p_c_ += std::sqrt(p.c_c * (2 - p.c_c) * p.mu_eff) * y_w;

  // Rank-mu over all lambda points; a negative weight is scaled by n / ||C^{-1/2} y||^2 so that a long bad
  // step cannot take more than its share off C.
  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
  double weight_sum = 0;
  for (int i = 0; i < lam; ++i) {
    const double w = p.weights[i];
    weight_sum += w;
    if (w == 0) continue;
    const double w_o = w >= 0 ? w : w * n / z.col(i).squaredNorm();
    rank_mu += w_o * y.col(i) * y.col(i).transpose();
  }
  const double delta_h = h_sigma ? 0 : p.c_c * (2 - p.c_c);
  C_ = (1 + p.c_1 * delta_h - p.c_1 - p.c_mu * weight_sum) * C_ + p.c_1 * p_c_ * p_c_.transpose() +
       p.c_mu * rank_mu;

  sigma_ *= std::exp(p.c_sigma / p.d_sigma * (ps_norm / p.chi_n - 1));

  ++generation_;
  z_.resize(n, 0);
  decompose();

  std::vector<double> sorted(lam);
  for (int i = 0; i < lam; ++i) sorted[i] = f[order[i]];
  best_history_.push_back(sorted[0]);
  if (best_history_.size() > history_window(n, lam)) best_history_.erase(best_history_.begin());
  stop_ = check_stop(sorted);
}

void Cmaes::decompose() {
  // C is symmetric up to rounding; the solver reads the lower triangle only, so make it exactly symmetric
  // to keep the eigenvectors and the state consistent.
  C_ = 0.5 * (C_ + C_.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C_);
  B_ = eig.eigenvectors();
  D_ = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

CmaesStop Cmaes::check_stop(const std::vector<double>& sorted_f) const {
  const int n = dimension();
  const double max_d = D_.maxCoeff(), min_d = D_.minCoeff();
  if (!(min_d > 0) || max_d * max_d > kMaxCondition * min_d * min_d) return CmaesStop::kConditionCov;

  bool tol_x = true;
  for (int i = 0; i < n; ++i)
    tol_x = tol_x && sigma_ * std::max(std::sqrt(C_(i, i)), std::abs(p_c_[i])) < options_.tol_x;
  if (tol_x) return CmaesStop::kTolX;

  if (best_history_.size() == history_window(n, lambda())) {
    std::vector<double> v = best_history_;
    v.insert(v.end(), sorted_f.begin(), sorted_f.end());
    const bool finite = std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    if (finite && *hi - *lo < options_.tol_fun) return CmaesStop::kTolFun;
  }

  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd moved = mean_ + 0.1 * sigma_ * D_[i] * B_.col(i);
    if (moved == mean_) return CmaesStop::kNoEffectAxis;
  }
  for (int i = 0; i < n; ++i)
    if (mean_[i] + 0.2 * sigma_ * std::sqrt(C_(i, i)) == mean_[i]) return CmaesStop::kNoEffectCoord;
  return CmaesStop::kNone;
}

std::string Cmaes::to_string() const {
  const int n = dimension();
  std::ostringstream out;
  out << "fishrl-cmaes 1\n";
  out << "n " << n << "\nlambda " << lambda() << "\nseed " << options_.seed << '\n';
  write(out, "sigma0", &options_.sigma0, 1);
  write(out, "tol_x", &options_.tol_x, 1);
  write(out, "tol_fun", &options_.tol_fun, 1);
  write(out, "lower", bounds_.lower.data(), n);
  write(out, "upper", bounds_.upper.data(), n);
  out << "periodic";
  for (bool b : bounds_.periodic) out << ' ' << int(b);
  out << "\ngeneration " << generation_ << "\nevaluations " << evaluations_ << '\n';
  write(out, "sigma", &sigma_, 1);
  write(out, "mean", mean_.data(), n);
  write(out, "p_sigma", p_sigma_.data(), n);
  write(out, "p_c", p_c_.data(), n);
  write(out, "C", C_.data(), C_.size());
  write(out, "best_f", &best_.f, 1);
  out << "best_evaluation " << best_.evaluation << '\n';
  write(out, "best_x", best_.x.data(), n);
  out << "history " << best_history_.size() << '\n';
  write(out, "history_f", best_history_.data(), Eigen::Index(best_history_.size()));
  out << "stop " << int(stop_) << "\npending " << z_.cols() << '\n';
  write(out, "z", z_.data(), z_.size());
  out << "rng " << rng_ << '\n';
  return out.str();
}

Cmaes Cmaes::from_string(const std::string& text) {
  StateReader in(text);
  in.expect("fishrl-cmaes");
  if (in.count() != 1) StateReader::fail("unknown version");
  Cmaes c;
  in.expect("n");
  const uint64_t n = in.count();
  in.expect("lambda");
  const uint64_t lam = in.count();
  if (n < 1 || n > 10000 || lam < 2 || lam > 100000) StateReader::fail("bad n or lambda");
  c.options_.lambda = int(lam);
  in.expect("seed");
  c.options_.seed = in.count();
  in.reals("sigma0", &c.options_.sigma0, 1);
  in.reals("tol_x", &c.options_.tol_x, 1);
  in.reals("tol_fun", &c.options_.tol_fun, 1);
  c.bounds_.lower.resize(n);
  c.bounds_.upper.resize(n);
  in.reals("lower", c.bounds_.lower.data(), n);
  in.reals("upper", c.bounds_.upper.data(), n);
  in.expect("periodic");
  for (uint64_t i = 0; i < n; ++i) c.bounds_.periodic.push_back(in.count() != 0);
  c.params_ = cmaes_parameters(int(n), int(lam));
  in.expect("generation");
  c.generation_ = in.count();
  in.expect("evaluations");
  c.evaluations_ = in.count();
  in.reals("sigma", &c.sigma_, 1);
  c.mean_.resize(n);
  c.p_sigma_.resize(n);
  c.p_c_.resize(n);
  c.C_.resize(n, n);
  in.reals("mean", c.mean_.data(), n);
  in.reals("p_sigma", c.p_sigma_.data(), n);
  in.reals("p_c", c.p_c_.data(), n);
  in.reals("C", c.C_.data(), c.C_.size());
  in.reals("best_f", &c.best_.f, 1);
  in.expect("best_evaluation");
  c.best_.evaluation = in.count();
  c.best_.x.resize(n);
  in.reals("best_x", c.best_.x.data(), n);
  in.expect("history");
  c.best_history_.resize(in.count());
  if (c.best_history_.size() > history_window(Eigen::Index(n), int(lam)))
    StateReader::fail("history too long");
  in.reals("history_f", c.best_history_.data(), Eigen::Index(c.best_history_.size()));
  in.expect("stop");
  const uint64_t stop = in.count();
  if (stop > uint64_t(CmaesStop::kNoEffectCoord)) StateReader::fail("bad stop reason");
  c.stop_ = CmaesStop(stop);
  in.expect("pending");
  const uint64_t pending = in.count();
  if (pending != 0 && pending != lam) StateReader::fail("bad pending count");
  c.z_.resize(n, pending);
  in.reals("z", c.z_.data(), c.z_.size());
  in.expect("rng");
  if (!(in.stream() >> c.rng_)) StateReader::fail("bad generator state");
  std::string rest;
  if (in.stream() >> rest) StateReader::fail("unexpected '" + rest + "' at the end");
  // C was written exactly symmetric, so decompose() gives back the B and D the saved run had.
  c.decompose();
  return c;
}

size_t cmaes_start_index(const std::vector<double>& f) {
  size_t best = f.size();
  for (size_t i = 0; i < f.size(); ++i)
    if (std::isfinite(f[i]) && (best == f.size() || f[i] < f[best])) best = i;
  if (best == f.size()) throw std::invalid_argument("cmaes_start_index: no finite value");
  return best;
}

}  // namespace fishrl
