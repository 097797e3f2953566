#include "run_dir_guard.h"

#include <google/protobuf/text_format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fishrl {

namespace fs = std::filesystem;

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// The job mode of the run in `dir` as its config.pbtxt says, "" if it cannot be read. Parsed leniently (no
// range checks, unknown fields skipped): only what the earlier run was matters, not whether its config would
// pass today's checks.
std::string mode_of_run(const std::string& dir) {
  std::ifstream in(dir + "/config.pbtxt");
  if (!in) return "";
  std::stringstream text;
  text << in.rdbuf();
  google::protobuf::TextFormat::Parser parser;
  parser.AllowUnknownField(true);
  RunConfig cfg;
  if (!parser.ParseFromString(text.str(), &cfg)) return "";
  return JobConfig::Mode_Name(cfg.job().mode());
}

// gaits.csv with a GAITS config, or one whose config no longer loads (an older schema): GaitsJob itself then
// compares every row with the search, and the env with that config.
bool holds_gait_search(const std::string& dir) {
  if (!fs::exists(dir + "/gaits.csv")) return false;
  const std::string mode = mode_of_run(dir);
  return mode.empty() || mode == "GAITS";
}

}  // namespace

std::vector<std::string> run_files_in(const std::string& dir) {
  std::vector<std::string> found;
  for (const char* f : {"config.pbtxt", "episodes.csv", "capture.fishrec"})
    if (fs::exists(fs::path(dir) / f)) found.push_back(f);
  return found;
}

void check_run_dir(const std::string& dir, const RunConfig& cfg, RunStart how) {
  const auto mode = cfg.job().mode();
  if (how == RunStart::kResume) {
    if (mode == JobConfig::PPO || mode == JobConfig::PIPELINE || mode == JobConfig::GAITS) return;
    throw RunDirError(
        "--resume " + dir + ": job " + JobConfig::Mode_Name(mode) +
        " cannot continue a run (PPO, PIPELINE and GAITS can); run it again with a new --run-dir");
  }
  const auto files = run_files_in(dir);
  if (files.empty()) return;
  if (how == RunStart::kEval)
    throw RunDirError(
        "run dir " + dir + " already holds a run (" + joined(files) +
        "): an evaluation writes a capture and episodes.csv of its own; give it a new --run-dir");
  if (mode == JobConfig::GAITS) {
    if (holds_gait_search(dir)) return;
    const std::string other = mode_of_run(dir);
    throw RunDirError("run dir " + dir + " holds a " + (other.empty() ? "run" : other + " run") +
                      ", not a gait search (" + joined(files) + "): give the gait search a new --run-dir");
  }
  throw RunDirError("run dir " + dir + " already holds a run (" + joined(files) +
                    "): continue it with --resume " + dir + ", or give this run a new --run-dir");
}

}  // namespace fishrl
