// Every tool that prints JSON prints JSON a parser accepts: fishrl-episode, fishrl-flow and fishrl-validate run
// as a user runs them, their stdout parsed by nlohmann, with a path that needs escaping (quote, backslash,
// space) and an early-stop reason among the strings; the paths that come back name the files written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace fs = std::filesystem;

namespace {

// The command's stdout (stderr to /dev/null) and exit code.
std::pair<std::string, int> run(const std::string& cmd) {
  std::string out;
  FILE* p = popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!p) return {"", -1};
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int st = pclose(p);
  return {out, WIFEXITED(st) ? WEXITSTATUS(st) : -1};
}

// Single-quoted for the shell: ' becomes '\''.
std::string sh(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

const std::string kBin = FISHRL_BIN_DIR;
const std::string kConfig = std::string(FISHRL_SOURCE_DIR) + "/deploy/configs/fish-test.pbtxt";
const std::string kGait = "0,0.01,0.03,0,12.566,0,0,1.5708,0";

struct ToolJson : ::testing::Test {
  fs::path dir;
  void SetUp() override {
    char tmpl[] = "/tmp/fishrl-json.XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir = fs::path(tmpl) / "out \"quoted\" \\ dir";
  }
  void TearDown() override { fs::remove_all(dir.parent_path()); }
};

TEST_F(ToolJson, EpisodeWithSnapshotsInADirectoryThatNeedsEscaping) {
  auto [out, rc] = run(kBin + "/fishrl-episode --config " + sh(kConfig) + " --gait " + kGait +
                       " --snapshots 0.5,1 --out-dir " + sh(dir.string()));
  ASSERT_EQ(rc, 0) << out;
  const auto j = nlohmann::json::parse(out);  // throws (fails the test) on anything that is not JSON
  EXPECT_TRUE(j.at("ct").is_number());
  EXPECT_EQ(j.at("steps").get<int>(), 200);
  EXPECT_TRUE(j.at("early_stop").is_null());
  EXPECT_TRUE(j.at("metrics").at("eta_pressure").is_number());
  EXPECT_TRUE(j.at("reward_terms").at("thrust").at("steps_nonzero").is_number_integer());
  ASSERT_EQ(j.at("snapshots").size(), 4u);  // a .vti and a .png per time
  for (const auto& f : j.at("snapshots")) EXPECT_TRUE(fs::exists(f.get<std::string>())) << f;
}

TEST_F(ToolJson, EpisodeThatStopsEarlyNamesItsReason) {
  // 0.03 rad per step on the tail and a slow omega: past the 20-degree limit in 12 steps.
  auto [out, rc] = run(kBin + "/fishrl-episode --config " + sh(kConfig) + " --gait 0,0,0.03,0,1,0,0,0,0");
  ASSERT_EQ(rc, 0) << out;
  const auto j = nlohmann::json::parse(out);
  ASSERT_TRUE(j.at("early_stop").is_string());
  EXPECT_NE(j.at("early_stop").get<std::string>().find("beyond limit"), std::string::npos);
  EXPECT_LT(j.at("steps").get<int>(), 200);
}

TEST_F(ToolJson, FlowAnalysisListsTheFilesItWrote) {
  auto [out, rc] = run(kBin + "/fishrl-flow --config " + sh(kConfig) + " --gait " + kGait +
                       " --no-line-plots --out-dir " + sh(dir.string()));
  ASSERT_EQ(rc, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_TRUE(j.at("window").at("whole_period").is_boolean());
  EXPECT_EQ(j.at("energy").at("link_3").size(), 5u);
  ASSERT_FALSE(j.at("wake").empty());
  EXPECT_TRUE(j.at("wake")[0].at("line").is_string());
  ASSERT_FALSE(j.at("files").empty());
  for (const auto& f : j.at("files")) EXPECT_TRUE(fs::exists(f.get<std::string>())) << f;
  for (const auto& im : j.at("images")) EXPECT_TRUE(fs::exists(im.at("file").get<std::string>())) << im;
}

TEST_F(ToolJson, ValidationCases) {
  auto [poisson, rc1] = run(kBin + "/fishrl-validate poisson --resolution 32");
  ASSERT_EQ(rc1, 0) << poisson;
  const auto p = nlohmann::json::parse(poisson);
  EXPECT_EQ(p.at("case"), "poisson");
  EXPECT_TRUE(p.at("plain").at("factors").is_array());
  auto [tg, rc2] = run(kBin + "/fishrl-validate taylor-green --resolutions 16,32 --t-end 0.1");
  const auto t = nlohmann::json::parse(tg);  // printed whether or not the order bar is met
  EXPECT_EQ(t.at("case"), "taylor-green");
  EXPECT_EQ(t.at("runs").size(), 2u);
  (void)rc2;
}

TEST_F(ToolJson, ValidationRefusesAGridTheMultigridCannotCoarsen) {
  auto [out, rc] = run(kBin + "/fishrl-validate taylor-green --resolutions 8 --t-end 0.1");
  EXPECT_EQ(rc, 2);  // a message, not an abort
  EXPECT_TRUE(out.empty());
}

}  // namespace
