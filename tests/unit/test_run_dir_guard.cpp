// The run-dir rule: a directory that holds a run is refused to a second run, naming --resume; a gait search
// continues its own; --resume is refused to jobs that cannot continue.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "config_load.h"
#include "run_dir_guard.h"

using namespace fishrl;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path p = fs::temp_directory_path() / ("fishrl-rundir-" + std::to_string(getpid()));
  TempDir() { fs::create_directories(p); }
  ~TempDir() { fs::remove_all(p); }
  std::string str() const { return p.string(); }
  void write(const std::string& name, const std::string& text) const {
    fs::create_directories((p / name).parent_path());
    std::ofstream(p / name) << text;
  }
};

RunConfig of_mode(const std::string& mode) {
  RunConfig c;
  JobConfig::Mode m = JobConfig::ROLLOUT;
  EXPECT_TRUE(JobConfig::Mode_Parse(mode, &m)) << mode;
  c.mutable_job()->set_mode(m);
  return c;
}

std::string refusal(const std::string& dir, const RunConfig& cfg, RunStart how) {
  try {
    check_run_dir(dir, cfg, how);
  } catch (const RunDirError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RunDir, AFreshOrLauncherPreparedDirIsFree) {
  TempDir d;
  EXPECT_EQ(refusal((d.p / "missing").string(), of_mode("PPO"), RunStart::kNew), "");
  d.write("logs/learner.log", "x");  // run-local.sh and run-study.sh write these before the learner starts
  d.write("study-config.pbtxt", "seed: 1\n");
  EXPECT_TRUE(run_files_in(d.str()).empty());
  EXPECT_EQ(refusal(d.str(), of_mode("PPO"), RunStart::kNew), "");
  EXPECT_EQ(refusal(d.str(), of_mode("ROLLOUT"), RunStart::kEval), "");
}

TEST(RunDir, ADirThatHoldsARunIsRefusedNamingResume) {
  TempDir d;
  d.write("config.pbtxt", config_to_text(of_mode("ROLLOUT")));
  d.write("episodes.csv", "episode_id\n");
  const std::string e = refusal(d.str(), of_mode("ROLLOUT"), RunStart::kNew);
  EXPECT_EQ(e, "run dir " + d.str() +
                   " already holds a run (config.pbtxt, episodes.csv): continue it with --resume " + d.str() +
                   ", or give this run a new --run-dir");
  EXPECT_NE(refusal(d.str(), of_mode("PPO"), RunStart::kEval).find("give it a new --run-dir"),
            std::string::npos);
  EXPECT_EQ(refusal(d.str(), of_mode("PPO"), RunStart::kResume), "");
}

TEST(RunDir, OnlyJobsThatCanContinueTakeResume) {
  TempDir d;
  for (const char* m : {"PPO", "PIPELINE", "GAITS"})
    EXPECT_EQ(refusal(d.str(), of_mode(m), RunStart::kResume), "") << m;
  for (const char* m : {"ROLLOUT", "BC"})
    EXPECT_NE(refusal(d.str(), of_mode(m), RunStart::kResume).find("cannot continue a run"),
              std::string::npos)
        << m;
}

TEST(RunDir, AGaitSearchContinuesItsOwnDirAndNoOtherRuns) {
  TempDir d;
  d.write("config.pbtxt", config_to_text(of_mode("GAITS")));
  d.write("episodes.csv", "episode_id\n");
  d.write("gaits.csv", "index\n");
  EXPECT_EQ(refusal(d.str(), of_mode("GAITS"), RunStart::kNew), "");
  // A pipeline's dir has a gaits.csv too, but it is not a gait search's to continue.
  d.write("config.pbtxt", config_to_text(of_mode("PIPELINE")));
  EXPECT_NE(
      refusal(d.str(), of_mode("GAITS"), RunStart::kNew).find("holds a PIPELINE run, not a gait search"),
      std::string::npos);
  fs::remove(d.p / "gaits.csv");
  d.write("config.pbtxt", config_to_text(of_mode("PPO")));
  EXPECT_NE(refusal(d.str(), of_mode("GAITS"), RunStart::kNew).find("holds a PPO run"), std::string::npos);
}
