// fishrl-study-stats: a study's margins over seeds as markdown (study_stats.h): per method and margin column
// the mean with its 95 % t-interval, the median with its distribution-free interval, wins and the verdict;
// the domination counts on (C_T, eta); the paired differences between methods. deploy/study-summary.sh
// appends it to OUT/summary.md.
//   fishrl-study-stats OUT [--paired A:B ...] [--columns c1,c2]
// Reads every OUT/<config>/seed<k>/summary.csv (method: the config path relative to OUT; seed: k). Bad input
// (a missing column, a cell that is not a number, an empty study) is named with its file and line, exit 2.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "study_stats.h"

namespace fs = std::filesystem;
namespace st = fishrl::study;

namespace {

// k of a directory named "seed<k>", or nullopt.
std::optional<int> seed_of(const std::string& dir) {
  if (dir.size() <= 4 || dir.compare(0, 4, "seed") != 0) return std::nullopt;
  int k = 0;
  const auto [end, ec] = std::from_chars(dir.data() + 4, dir.data() + dir.size(), k);
  if (ec != std::errc() || end != dir.data() + dir.size()) return std::nullopt;
  return k;
}

st::Study read_study(const std::string& out) {
  if (!fs::is_directory(out)) throw st::StudyError(out + ": no such directory");
  std::vector<st::Run> runs;
  std::vector<std::string> ignored;
  const fs::path root = fs::path(out).lexically_normal();
  for (const auto& e :
       fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied)) {
    if (!e.is_regular_file() || e.path().filename() != "summary.csv") continue;
    const fs::path seed_dir = e.path().parent_path();
    const auto seed = seed_of(seed_dir.filename().string());
    const fs::path method = seed_dir.parent_path().lexically_relative(root);
    if (!seed || method.empty() || method == ".") {
      ignored.push_back(e.path().string());
      continue;
    }
    std::ifstream in(e.path(), std::ios::binary);
    if (!in) throw st::StudyError(e.path().string() + ": cannot read it");
    std::stringstream text;
    text << in.rdbuf();
    runs.push_back(st::parse_summary_csv(text.str(), e.path().string(), method.generic_string(), *seed));
    // The training curve, where the run dir (not an archive of its summaries only) has it.
    const fs::path episodes = seed_dir / "episodes.csv";
    if (std::ifstream ep(episodes, std::ios::binary); ep) {
      std::stringstream et;
      et << ep.rdbuf();
      runs.back().ppo_returns = st::ppo_returns_from_episodes_csv(et.str(), episodes.string());
    }
  }
  for (const auto& f : ignored)
    std::fprintf(stderr, "fishrl-study-stats: ignored %s (not OUT/<config>/seed<k>/summary.csv)\n",
                 f.c_str());
  return st::make_study(std::move(runs), out);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "fishrl-study-stats: a study's margins over seeds (mean and 95 % t-interval, median and its "
      "distribution-free interval, wins, verdict), the domination counts on (C_T, eta) and the paired "
      "differences between methods, as markdown on stdout"};
  std::string out;
  std::vector<std::string> paired_args, columns;
  app.add_option("OUT", out, "the study directory: OUT/<config>/seed<k>/summary.csv")->required();
  app.add_option("--paired", paired_args,
                 "A:B: the paired difference A - B only for these methods (config paths relative to OUT); "
                 "repeat it for more pairs (default: every pair that shares seeds)")
      ->expected(1)
      ->take_all();
  app.add_option("--columns", columns,
                 "the columns to summarise, comma-separated (default: every column whose name contains "
                 "'_minus_')")
      ->delimiter(',')
      ->expected(1)
      ->take_all();
  CLI11_PARSE(app, argc, argv);
  st::ReportOptions opt;
  opt.columns = columns;
  for (const auto& p : paired_args) {
    const size_t colon = p.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == p.size()) {
      std::fprintf(stderr, "fishrl-study-stats: --paired %s: expected A:B (two methods)\n", p.c_str());
      return 2;
    }
    opt.paired.emplace_back(p.substr(0, colon), p.substr(colon + 1));
  }
  try {
    const std::string md = st::report(read_study(out), opt);
    std::fputs(md.c_str(), stdout);
  } catch (const st::StudyError& e) {
    std::fprintf(stderr, "fishrl-study-stats: %s\n", e.what());
    return 2;
  } catch (const fs::filesystem_error& e) {
    std::fprintf(stderr, "fishrl-study-stats: %s\n", e.what());
    return 2;
  }
  return 0;
}
