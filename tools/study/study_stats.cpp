#include "study_stats.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace fishrl::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of I_x(a, b) (Numerical Recipes' betacf), converging fast for x < (a+1)/(a+b+2).
double beta_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));  // the even step
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));  // the odd step
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1) < kEps) break;
  }
  return h;
}

// P(T > t) for t >= 0, computed as the tail itself (not 1 - cdf), so it keeps its digits far out.
double t_upper_tail(double t, double df) {
  const double t2 = t * t;
  return 0.5 * incomplete_beta(df / 2, 0.5, df / (df + t2));
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

std::string where(const Run& r) { return r.file + ":" + std::to_string(r.line); }

// Five significant digits; "-" for NaN.
std::string num(double x) {
  if (std::isnan(x)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.5g", x);
  return b;
}

std::string interval(const std::optional<Interval>& i) {
  if (!i) return "-";
  std::string out = "[";
  out += num(i->lo) + ", " + num(i->hi) + "]";
  return out;
}

std::string percent(double p) {
  char b[16];
  std::snprintf(b, sizeof b, "%.1f %%", 100 * p);
  return b;
}

// "1-3, 5": runs of consecutive seeds as ranges.
std::string seeds_text(const std::vector<int>& seeds) {
  std::string out;
  for (size_t i = 0; i < seeds.size();) {
    size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(seeds[i]);
    if (j > i) out += (j == i + 1 ? ", " : "-") + std::to_string(seeds[j]);
    i = j + 1;
  }
  return out.empty() ? "-" : out;
}

std::string count(size_t n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); }

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

// The distinct cells of a method's runs in a column ("1", "0.02, 0.05"), "-" where none has one.
std::string distinct_cells(const Study& s, const std::string& method, const std::string& column) {
  std::vector<std::string> seen;
  for (const auto& r : s.runs) {
    if (r.method != method) continue;
    const auto it = r.cells.find(column);
    if (it == r.cells.end() || it->second.empty()) continue;
    if (std::find(seen.begin(), seen.end(), it->second) == seen.end()) seen.push_back(it->second);
  }
  return seen.empty() ? "-" : join(seen);
}

}  // namespace

double incomplete_beta(double a, double b, double x) {
  if (!(a > 0 && b > 0 && x >= 0 && x <= 1))
    throw std::invalid_argument("incomplete_beta: needs a, b > 0 and 0 <= x <= 1");
  if (x == 0 || x == 1) return x;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * beta_fraction(a, b, x) / a;
  return 1 - front * beta_fraction(b, a, 1 - x) / b;
}

double student_t_cdf(double t, double df) {
  if (!(df > 0)) throw std::invalid_argument("student_t_cdf: needs df > 0");
  if (std::isnan(t)) return kNaN;
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  const double tail = t_upper_tail(std::fabs(t), df);
  return t >= 0 ? 1 - tail : tail;
}

double student_t_quantile(double p, double df) {
  if (!(p > 0 && p < 1 && df > 0))
    throw std::invalid_argument("student_t_quantile: needs 0 < p < 1 and df > 0");
  if (p < 0.5) return -student_t_quantile(1 - p, df);
  if (p == 0.5) return 0;
  const double q = 1 - p;  // the upper tail to find: t_upper_tail decreases from 1/2 at t = 0
  double lo = 0, hi = 1;
  while (t_upper_tail(hi, df) > q) {
    lo = hi;
    hi *= 2;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 400 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (t_upper_tail(mid, df) > q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double t95(double df) { return student_t_quantile(0.975, df); }

MeanCI mean_ci(std::span<const double> x) {
  MeanCI m;
  m.n = x.size();
  if (m.n == 0) {
    m.mean = m.sd = kNaN;
    return m;
  }
  double sum = 0;
  for (double v : x) sum += v;
  m.mean = sum / double(m.n);
  if (m.n == 1) {
    m.sd = kNaN;
    return m;
  }
  double ss = 0;
  for (double v : x) ss += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(ss / double(m.n - 1));
  const double half = t95(double(m.n - 1)) * m.sd / std::sqrt(double(m.n));
  m.ci = Interval{m.mean - half, m.mean + half};
  return m;
}

double binomial_half_cdf(long k, size_t n) {
  if (k < 0) return 0;
  if (size_t(k) >= n) return 1;
  const double ln_total = std::lgamma(double(n) + 1) - double(n) * std::log(2.0);
  double p = 0;
  for (long i = 0; i <= k; ++i)
    p += std::exp(ln_total - std::lgamma(double(i) + 1) - std::lgamma(double(n) - double(i) + 1));
  return std::min(p, 1.0);
}

MedianCI median_ci(std::span<const double> x, double level) {
  MedianCI m;
  m.n = x.size();
  if (m.n == 0) {
    m.median = kNaN;
    return m;
  }
  std::vector<double> v(x.begin(), x.end());
  std::sort(v.begin(), v.end());
  const size_t n = m.n;
  m.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  if (n < 2) return m;
  auto coverage = [n](size_t r) { return 1 - 2 * binomial_half_cdf(long(r) - 1, n); };
  size_t r = 1;  // [min, max], the widest, whatever its coverage
  while (2 * (r + 1) <= n && coverage(r + 1) >= level) ++r;
  m.rank = r;
  m.coverage = coverage(r);
  m.ci = Interval{v[r - 1], v[n - r]};
  return m;
}

std::string verdict(const MeanCI& m) {
  if (m.n == 0) return "no data";
  if (!m.ci) return "no interval at n = " + std::to_string(m.n);
  if (m.ci->excludes_zero()) return m.ci->lo > 0 ? "finding: above 0" : "finding: below 0";
  return "indistinguishable at n = " + std::to_string(m.n);
}

bool dominates(double ct_a, double eta_a, double ct_b, double eta_b) {
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  const double ea = ct_a > 0 ? eta_a : kNone, eb = ct_b > 0 ? eta_b : kNone;
  return ct_a >= ct_b && ea >= eb && (ct_a > ct_b || ea > eb);
}

Run parse_summary_csv(std::string_view text, const std::string& file, const std::string& method, int seed) {
  Run r;
  r.method = method, r.seed = seed, r.file = file;
  size_t line_no = 0, header_line = 0;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (trim(line).empty()) continue;
    const std::string at = file + ":" + std::to_string(line_no) + ": ";
    std::vector<std::string> fields = split(line);
    if (!header_line) {
      header_line = line_no;
      for (const auto& f : fields) {
        if (f.empty()) throw StudyError(at + "an empty column name in the header");
        if (std::find(r.header.begin(), r.header.end(), f) != r.header.end())
          throw StudyError(at + "the column '" + f + "' twice in the header");
        r.header.push_back(f);
      }
      continue;
    }
    if (r.line)
      throw StudyError(at + "a second data row (a summary.csv holds one run; the first is on line " +
                       std::to_string(r.line) + ")");
    if (fields.size() != r.header.size())
      throw StudyError(at + count(fields.size(), "field") + " where the header (line " +
                       std::to_string(header_line) + ") has " + count(r.header.size(), "column"));
    r.line = line_no;
    for (size_t i = 0; i < fields.size(); ++i) r.cells[r.header[i]] = fields[i];
  }
  if (!header_line) throw StudyError(file + ":1: empty (no header, no data row)");
  if (!r.line)
    throw StudyError(file + ":" + std::to_string(header_line + 1) +
                     ": no data row under the header (the run wrote no result)");
  return r;
}

std::vector<std::string> Study::methods() const {
  std::vector<std::string> m;
  for (const auto& r : runs)
    if (m.empty() || m.back() != r.method) m.push_back(r.method);
  return m;  // runs are sorted by method
}

bool Study::has_column(const std::string& c) const {
  return std::find(columns.begin(), columns.end(), c) != columns.end();
}

Study make_study(std::vector<Run> runs, const std::string& where_dir) {
  if (runs.empty())
    throw StudyError(where_dir + ": an empty study (no " + where_dir + "/<config>/seed<k>/summary.csv)");
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
    return a.method != b.method ? a.method < b.method : a.seed < b.seed;
  });
  Study s;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (i && runs[i].method == runs[i - 1].method && runs[i].seed == runs[i - 1].seed)
      throw StudyError(runs[i].file + ": method '" + runs[i].method + "' has seed " +
                       std::to_string(runs[i].seed) + " twice (also " + runs[i - 1].file + ")");
    for (const auto& c : runs[i].header)
      if (!s.has_column(c)) s.columns.push_back(c);
  }
  s.runs = std::move(runs);
  return s;
}

std::vector<std::string> margin_columns(const Study& s) {
  std::vector<std::string> m;
  for (const auto& c : s.columns)
    if (c.find("_minus_") != std::string::npos) m.push_back(c);
  return m;
}

std::optional<double> number(const Run& r, const std::string& column) {
  const auto it = r.cells.find(column);
  if (it == r.cells.end() || it->second.empty()) return std::nullopt;
  const std::string& cell = it->second;
  double v = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ec != std::errc() || end != cell.data() + cell.size())
    throw StudyError(where(r) + ": column '" + column + "': '" + cell + "' is not a number");
  if (!std::isfinite(v))
    throw StudyError(where(r) + ": column '" + column + "': '" + cell +
                     "' is not a finite number (a failed run? leave the cell empty to skip it)");
  return v;
}

ColumnSummary summarise(const Study& s, const std::string& method, const std::string& column) {
  ColumnSummary c;
  c.method = method, c.column = column;
  std::vector<double> v;
  for (const auto& r : s.runs) {
    if (r.method != method) continue;
    const auto x = number(r, column);
    if (!x) {
      ++c.empty;
      continue;
    }
    v.push_back(*x);
    c.seeds.push_back(r.seed);
    if (*x > 0) ++c.wins;
  }
  c.mean = mean_ci(v);
  c.median = median_ci(v);
  c.min = v.empty() ? kNaN : *std::min_element(v.begin(), v.end());
  c.max = v.empty() ? kNaN : *std::max_element(v.begin(), v.end());
  return c;
}

std::map<int, double> by_seed(const Study& s, const std::string& method, const std::string& column) {
  std::map<int, double> m;
  for (const auto& r : s.runs)
    if (r.method == method)
      if (const auto x = number(r, column)) m[r.seed] = *x;
  return m;
}

PairedDifference paired(const std::map<int, double>& a, const std::map<int, double>& b) {
  PairedDifference p;
  std::vector<double> d;
  for (const auto& [seed, va] : a) {
    const auto it = b.find(seed);
    if (it == b.end()) continue;
    p.seeds.push_back(seed);
    d.push_back(va - it->second);
    if (va > it->second) ++p.a_above;
  }
  p.diff = mean_ci(d);
  return p;
}

std::optional<std::array<std::string, 4>> domination_columns(const Study& s, const std::string& margin) {
  const size_t at = margin.find("_minus_");
  if (at == std::string::npos) return std::nullopt;
  const std::string ppo = margin.substr(0, at), base = margin.substr(at + 7);
  const size_t last = ppo.rfind('_');
  const std::string prefix = last == std::string::npos ? "" : ppo.substr(0, last + 1);
  if (!s.has_column(ppo + "_ct") || !s.has_column(ppo + "_eta")) return std::nullopt;
  for (const std::string& b : {prefix + base, base})
    if (s.has_column(b + "_ct") && s.has_column(b + "_eta"))
      return std::array<std::string, 4>{ppo + "_ct", ppo + "_eta", b + "_ct", b + "_eta"};
  return std::nullopt;
}

DominationCount domination(const Study& s, const std::string& method,
                           const std::array<std::string, 4>& cols) {
  DominationCount d;
  for (const auto& r : s.runs) {
    if (r.method != method) continue;
    std::array<double, 4> v{};
    bool all = true;
    for (size_t i = 0; i < 4; ++i) {
      const auto x = number(r, cols[i]);
      all = all && x.has_value();
      if (x) v[i] = *x;
    }
    if (!all) {
      ++d.empty;
      continue;
    }
    ++d.n;
    if (dominates(v[0], v[1], v[2], v[3]))
      ++d.ppo;
    else if (dominates(v[2], v[3], v[0], v[1]))
      ++d.baseline;
    else
      ++d.neither;
  }
  return d;
}

std::vector<double> ppo_returns_from_episodes_csv(std::string_view text, const std::string& file) {
  std::vector<double> out;
  size_t line_no = 0, pos = 0;
  int tag_col = -1, ret_col = -1;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    std::vector<std::string_view> cells;
    for (size_t a = 0;;) {
      const size_t b = line.find(',', a);
      cells.push_back(line.substr(a, b == std::string_view::npos ? std::string_view::npos : b - a));
      if (b == std::string_view::npos) break;
      a = b + 1;
    }
    if (line_no == 1) {
      for (size_t c = 0; c < cells.size(); ++c) {
        if (cells[c] == "tag") tag_col = int(c);
        if (cells[c] == "return") ret_col = int(c);
      }
      if (tag_col < 0 || ret_col < 0)
        throw StudyError(file + ":1: the header has no 'tag' and 'return' columns (not an episodes.csv?)");
      continue;
    }
    if (int(cells.size()) <= std::max(tag_col, ret_col) || cells[size_t(tag_col)] != "ppo") continue;
    const std::string cell(cells[size_t(ret_col)]);
    char* rest = nullptr;
    const double v = std::strtod(cell.c_str(), &rest);
    if (cell.empty() || *rest != '\0' || !std::isfinite(v))
      throw StudyError(file + ":" + std::to_string(line_no) + ": return '" + cell + "' is not a number");
    out.push_back(v);
  }
  return out;
}

TrainingCurve training_curve(std::span<const double> returns, size_t window, size_t after) {
  TrainingCurve c;
  c.episodes = returns.size();
  if (window == 0 || returns.size() < window) return c;
  auto mean_at = [&](size_t start) {
    double sum = 0;
    for (size_t k = start; k < start + window; ++k) sum += returns[k];
    return sum / double(window);
  };
  c.first = mean_at(0);
  c.last = mean_at(returns.size() - window);
  for (size_t start = after; start + window <= returns.size(); ++start) {
    const double m = mean_at(start);
    if (!c.lowest_after || m < *c.lowest_after) c.lowest_after = m;
  }
  return c;
}

namespace {

// Per run: the BC start's return against the lowest 10-episode mean of training after episode 20 (issue 35:
// training should improve on its start, not wander below it). The training returns are of the stochastic
// policy, the BC start's of the deterministic one; a run stays "above its start" when every later window is.
std::string stability_section(const Study& s) {
  bool any = false;
  for (const auto& r : s.runs) any = any || !r.ppo_returns.empty();
  if (!any) return "";
  std::string md =
      "\n## Training stability\n\nPPO's training returns (episodes.csv, tag ppo: the stochastic policy) in "
      "windows of 10 episodes, against the BC start's deterministic return (bc_return). lowest after 20: the "
      "lowest window that starts after episode 20.\n\n| method | seed | episodes | BC start | first 10 | "
      "lowest "
      "after 20 | last 10 | lowest - BC start |\n|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, std::pair<size_t, size_t>> above;  // method -> (runs above their start, runs)
  for (const auto& r : s.runs) {
    if (r.ppo_returns.empty()) continue;
    const TrainingCurve c = training_curve(r.ppo_returns);
    const auto bc = number(r, "bc_return");
    auto f = [](const std::optional<double>& v) { return v ? num(*v) : std::string("-"); };
    std::string diff = "-";
    if (bc && c.lowest_after) {
      diff = num(*c.lowest_after - *bc);
      ++above[r.method].second;
      if (*c.lowest_after >= *bc) ++above[r.method].first;
    }
    md += "| " + r.method + " | " + std::to_string(r.seed) + " | " + std::to_string(c.episodes) + " | " +
          f(bc) + " | " + f(c.first) + " | " + f(c.lowest_after) + " | " + f(c.last) + " | " + diff + " |\n";
  }
  md += "\n";
  for (const auto& [m, n] : above)
    md += "- " + m + ": " + std::to_string(n.first) + " of " + std::to_string(n.second) +
          " runs never fall below their BC start after episode 20\n";
  return md;
}

}  // namespace

std::string report(const Study& s, const ReportOptions& o) {
  const std::vector<std::string> methods = s.methods();
  std::vector<std::string> columns = o.columns.empty() ? margin_columns(s) : o.columns;
  for (const auto& c : columns)
    if (!s.has_column(c))
      throw StudyError(s.runs.front().file + ":1: no column '" + c +
                       "', nor in any other summary.csv of the study (its margin columns: " +
                       join(margin_columns(s)) + ")");
  for (const auto& [a, b] : o.paired)
    for (const auto& m : {a, b})
      if (std::find(methods.begin(), methods.end(), m) == methods.end())
        throw StudyError("paired comparison " + a + ":" + b + ": the study has no method '" + m +
                         "' (its methods: " + join(methods) + ")");

  std::string md;
  md += "## Over seeds (fishrl-study-stats)\n\n";
  md +=
      "n: the seeds with a number in that column; empty: runs without one (an empty cell, or a summary.csv "
      "of an "
      "older build without the column), skipped. Mean with its 95 % t-interval; median with a "
      "distribution-free "
      "interval from the order statistics (its actual coverage in brackets: below 95 % for n <= 5); wins: "
      "seeds "
      "with a margin > 0. A margin or a difference is a finding only where its interval excludes 0.\n\n";
  md += "| method | seeds | alpha | beta |\n|---|---|---|---|\n";
  for (const auto& m : methods) {
    std::vector<int> seeds;
    for (const auto& r : s.runs)
      if (r.method == m) seeds.push_back(r.seed);
    md += "| " + m + " | " + seeds_text(seeds) + " | " + distinct_cells(s, m, "alpha") + " | " +
          distinct_cells(s, m, "beta") + " |\n";
  }

  for (const auto& c : columns) {
    md += "\n### " + c + "\n\n";
    md +=
        "| method | n | empty | mean | 95 % t-interval | median | median interval (coverage) | min | max | "
        "wins | "
        "verdict |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& m : methods) {
      const ColumnSummary cs = summarise(s, m, c);
      const std::string med_ci =
          cs.median.ci ? interval(cs.median.ci) + " (" + percent(cs.median.coverage) + ")" : "-";
      md += "| " + m + " | " + std::to_string(cs.mean.n) + " | " + std::to_string(cs.empty) + " | " +
            num(cs.mean.mean) + " | " + interval(cs.mean.ci) + " | " + num(cs.median.median) + " | " +
            med_ci + " | " + num(cs.min) + " | " + num(cs.max) + " | " + std::to_string(cs.wins) + " of " +
            std::to_string(cs.mean.n) + " | " + verdict(cs.mean) + " |\n";
    }
    std::vector<std::string> without;
    for (const auto& r : s.runs)
      if (!r.cells.count(c)) without.push_back(r.method + "/seed" + std::to_string(r.seed));
    if (!without.empty())
      md += "\nWithout this column (a summary.csv of an older build), counted as empty: " + join(without) +
            ".\n";
  }

  bool any_domination = false;
  for (const auto& c : columns) {
    const auto cols = domination_columns(s, c);
    if (!cols) continue;
    if (!any_domination)
      md +=
          "\n## Domination on (C_T, eta)\n\nSeeds on which PPO dominates its baseline gait: both C_T and eta "
          ">= "
          "the gait's, at least one strictly (eta counts only where C_T > 0, as in the gait search's Pareto "
          "front); the reverse; neither (a trade-off, or equal).\n";
    any_domination = true;
    md += "\n### " + c + ": (" + (*cols)[0] + ", " + (*cols)[1] + ") against (" + (*cols)[2] + ", " +
          (*cols)[3] + ")\n\n";
    md +=
        "| method | n | PPO dominates | baseline dominates | neither | empty |\n|---|---|---|---|---|---|\n";
    for (const auto& m : methods) {
      const DominationCount d = domination(s, m, *cols);
      md += "| " + m + " | " + std::to_string(d.n) + " | " + std::to_string(d.ppo) + " of " +
            std::to_string(d.n) + " | " + std::to_string(d.baseline) + " | " + std::to_string(d.neither) +
            " | " + std::to_string(d.empty) + " |\n";
    }
  }

  std::vector<std::pair<std::string, std::string>> pairs = o.paired;
  if (pairs.empty())
    for (size_t i = 0; i < methods.size(); ++i)
      for (size_t j = i + 1; j < methods.size(); ++j) pairs.emplace_back(methods[i], methods[j]);
  md +=
      "\n## Paired differences\n\nA - B in each margin over the seeds both have with a number (pairing by "
      "seed "
      "cancels the noise two runs of a seed share, such as the same trig search and clone): mean, 95 % "
      "t-interval, the seeds on which A is above. Where the two methods' rewards differ (alpha, beta), their "
      "margins are in different units.\n";
  for (const auto& c : columns) {
    std::string rows;
    for (const auto& [a, b] : pairs) {
      const PairedDifference p = paired(by_seed(s, a, c), by_seed(s, b, c));
      if (p.diff.n == 0 && o.paired.empty()) continue;  // by default only the pairs that share seeds
      std::string note;
      for (const char* w : {"alpha", "beta"}) {
        const std::string va = distinct_cells(s, a, w), vb = distinct_cells(s, b, w);
        if (va != vb)
          note += std::string(note.empty() ? "rewards differ: " : ", ") + w + " " + va + " vs " + vb;
      }
      rows += "| " + a + " | " + b + " | " + std::to_string(p.diff.n) + " | " + seeds_text(p.seeds) + " | " +
              num(p.diff.mean) + " | " + interval(p.diff.ci) + " | " + std::to_string(p.a_above) + " of " +
              std::to_string(p.diff.n) + " | " + verdict(p.diff) + " | " + note + " |\n";
    }
    md += "\n### " + c + "\n\n";
    if (rows.empty()) {
      md += "No two methods share a seed with a number here.\n";
      continue;
    }
    md +=
        "| A | B | n | seeds | mean A - B | 95 % t-interval | A above | verdict | note |\n"
        "|---|---|---|---|---|---|---|---|---|\n" +
        rows;
  }
  md += stability_section(s);
  return md;
}

}  // namespace fishrl::study
