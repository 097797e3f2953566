// fishrl-study-stats' arithmetic: a study (OUT/<config>/seed<k>/summary.csv, one run per config and seed) as
// numbers over seeds. Per method and margin column (a column whose name contains "_minus_": PPO's return
// minus a baseline gait's), the mean with its 95 % t-interval, the median with a distribution-free interval,
// and the wins; the seeds on which PPO dominates its baseline on (C_T, eta); and paired differences between
// two methods over the seeds both have. A difference is a finding only where its interval excludes zero
// (Henderson et al. 2018; docs: learning-from-gaits.md, "Statistics for RL comparisons"). Everything here is
// pure: the files are read by the caller (study_stats_main.cpp).
#pragma once
#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fishrl::study {

// ---- Student's t

// The regularised incomplete beta function I_x(a, b) for a, b > 0 and 0 <= x <= 1, by its continued fraction
// (Lentz's method; Numerical Recipes 6.4), to about 1e-14.
double incomplete_beta(double a, double b, double x);

// P(T <= t) for Student's t with df > 0 degrees of freedom: 1 - I_{df/(df+t^2)}(df/2, 1/2) / 2 for t >= 0.
double student_t_cdf(double t, double df);

// The p-quantile of Student's t (0 < p < 1, df > 0, df need not be whole), by bisection on the tail
// I_{df/(df+t^2)}(df/2, 1/2) / 2 = 1 - p, to a relative 1e-12. Throws std::invalid_argument outside the
// domain.
double student_t_quantile(double p, double df);

// The two-sided 95 % critical value t(0.975, df): 12.706 at df = 1, 2.045 at df = 29, 1.960 as df ->
// infinity.
double t95(double df);

// ---- Intervals

struct Interval {
  double lo = 0, hi = 0;
  bool excludes_zero() const { return lo > 0 || hi < 0; }
};

// The mean of n values and its 95 % t-interval mean +- t95(n-1) s / sqrt(n) (s the sample standard deviation,
// n - 1 in its denominator). n = 1: a mean, no sd, no interval; n = 0: nothing (mean and sd NaN).
struct MeanCI {
  size_t n = 0;
  double mean = 0, sd = 0;
  std::optional<Interval> ci;
};
MeanCI mean_ci(std::span<const double> x);

// P(B <= k) for B ~ Binomial(n, 1/2).
double binomial_half_cdf(long k, size_t n);

// The median (the mean of the middle two for even n) and a distribution-free interval for it from the order
// statistics: [x_(r), x_(n+1-r)] covers the median with probability 1 - 2 P(B <= r-1), B ~ Binomial(n, 1/2),
// whatever the distribution (continuous). r is the largest rank whose coverage is >= `level`; where none is
// (n <= 5 at 95 %), [min, max] with its smaller coverage 1 - 2^(1-n): `coverage` always says what it is.
// n = 1: no interval (coverage 0).
struct MedianCI {
  size_t n = 0;
  double median = 0;
  std::optional<Interval> ci;
  double coverage = 0;  // the interval's actual coverage probability
  size_t rank = 0;      // r: the interval is the r-th smallest to the r-th largest
};
MedianCI median_ci(std::span<const double> x, double level = 0.95);

// The words for a mean difference: "finding: above 0" or "finding: below 0" only where its interval excludes
// zero, else "indistinguishable at n = N"; "no interval at n = 1"; "no data" at n = 0.
std::string verdict(const MeanCI& m);

// a dominates b on (C_T, eta): both >= and one >, with eta counted only where C_T > 0 (learner/pareto.h's
// objectives: making drag has no efficiency, its eta counts as -infinity).
bool dominates(double ct_a, double eta_a, double ct_b, double eta_b);

// ---- A study

// Bad input: the message names the file and the line ("FILE:LINE: ...").
struct StudyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One run: the one data row of OUT/<method>/seed<seed>/summary.csv, by column name (cells as written).
struct Run {
  std::string method;
  int seed = 0;
  std::string file;                          // for messages
  size_t line = 0;                           // of the data row
  std::vector<std::string> header;           // the file's columns in order
  std::map<std::string, std::string> cells;  // by column name
  std::vector<double> ppo_returns;  // PPO's training returns in episode order (episodes.csv), if read
};

// The returns of the rows tagged "ppo" of a run's episodes.csv, in file order (episode order). Throws
// StudyError naming the file and line on a header without tag and return or a return that is not a number.
std::vector<double> ppo_returns_from_episodes_csv(std::string_view text, const std::string& file);

// How a training curve went: the means of every 10 consecutive episodes. first: the first window's;
// lowest_after: the lowest among the windows that start after episode `after` (1-based: episodes after+1 ..
// after+window and later); last: the last window's. Empty where the run has too few episodes.
struct TrainingCurve {
  size_t episodes = 0;
  std::optional<double> first, lowest_after, last;
};
TrainingCurve training_curve(std::span<const double> returns, size_t window = 10, size_t after = 20);

// summary.csv's text (a header line and one data row, comma-separated, no quoting) as a Run. Throws
// StudyError for an empty file, a repeated column name, a row whose field count is not the header's, no data
// row or a second one.
Run parse_summary_csv(std::string_view text, const std::string& file, const std::string& method, int seed);

struct Study {
  std::vector<Run> runs;  // by method, then seed
  std::vector<std::string>
      columns;  // every file's columns, in the order first seen (older builds have fewer)
  std::vector<std::string> methods() const;  // sorted
  bool has_column(const std::string& c) const;
};

// The runs as a study. Throws StudyError if there are none (`where`: the directory, for the message) or a
// method has a seed twice.
Study make_study(std::vector<Run> runs, const std::string& where);

// The columns whose name contains "_minus_", in the study's order.
std::vector<std::string> margin_columns(const Study& s);

// A run's number in `column`: nullopt where the cell is empty or the run's file has no such column (a run
// that did not produce it). Throws StudyError "FILE:LINE: column 'c': 'x' is not a number" otherwise (also
// for nan and inf).
std::optional<double> number(const Run& r, const std::string& column);

// One method's numbers in one column over its seeds.
struct ColumnSummary {
  std::string method, column;
  std::vector<int> seeds;  // those with a number
  size_t empty = 0;        // runs without one
  MeanCI mean;
  MedianCI median;
  double min = 0, max = 0;
  size_t wins = 0;  // values > 0
};
ColumnSummary summarise(const Study& s, const std::string& method, const std::string& column);

// a - b per seed over the seeds where both have a number, and its mean with the t-interval.
struct PairedDifference {
  std::vector<int> seeds;
  MeanCI diff;
  size_t a_above = 0;  // seeds with a > b
};
PairedDifference paired(const std::map<int, double>& a, const std::map<int, double>& b);

// A method's numbers in a column by seed (the seeds without one left out).
std::map<int, double> by_seed(const Study& s, const std::string& method, const std::string& column);

// The (C_T, eta) columns of a margin's two sides: "P_minus_B" compares P_ct, P_eta with B_ct, B_eta, where B
// takes P's prefix ("fine_ppo_minus_best_gait": fine_ppo_* against fine_best_gait_*), or without it if the
// study has only that ("ppo_minus_opt_gait": opt_gait_*). nullopt where the study lacks one of the four:
// {ppo_ct, ppo_eta, baseline_ct, baseline_eta}.
std::optional<std::array<std::string, 4>> domination_columns(const Study& s, const std::string& margin);

// Over a method's seeds with all four numbers: how often PPO dominates its baseline, the reverse, neither.
struct DominationCount {
  size_t n = 0, ppo = 0, baseline = 0, neither = 0;
  size_t empty = 0;  // runs missing one of the four numbers
};
DominationCount domination(const Study& s, const std::string& method, const std::array<std::string, 4>& cols);

// ---- The report

struct ReportOptions {
  std::vector<std::string> columns;                         // empty: every margin column
  std::vector<std::pair<std::string, std::string>> paired;  // empty: every pair of methods that share seeds
};

// The markdown tables: the methods; per method and column n, mean, t-interval, median and its interval, min,
// max, wins and the verdict; the domination counts; the paired differences. Throws StudyError for a column or
// a paired method the study does not have, and (from number()) for a cell that is not a number.
std::string report(const Study& s, const ReportOptions& o);

}  // namespace fishrl::study
