// fishrl-flow and fishrl-episode run as a user runs them, on the 16-cells-per-length test config: every file
// is written, pictures are valid PNGs of the expected size, the .vti snapshot is well-formed XML with the
// grid's extent, a checkpoint or weights file drives the episode, and bad input is refused with the option
// named (exit code 1, never a crash). --threads (fishrl-episode, fishrl-flow, fishrl-validate,
// fishrl-worker): two threads print one thread's numbers, and a bad count is refused naming the option.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "checkpoint.h"
#include "config_load.h"
#include "ppo_job.h"
#include "ppo_learner.h"

namespace fs = std::filesystem;

namespace {

const std::string kBin = FISHRL_BIN_DIR,
                  kConfig = std::string(FISHRL_SOURCE_DIR) + "/deploy/configs/fish-test.pbtxt";
const std::string kGait = "0,0.01,0.03,0,9.42,0,0,1.5708,0";

struct Exec {
  int status = -1;  // exit code, or -1 if the process did not exit normally (a crash)
  std::string out, err;
};

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Exec exec(const std::string& args, const fs::path& dir) {
  fs::create_directories(dir);
  const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  const int rc = std::system((args + " >" + out + " 2>" + err).c_str());
  Exec e;
  e.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  e.out = slurp(out);
  e.err = slurp(err);
  return e;
}

// Each test's own directory under /tmp, removed when the test passes (kept for a look when it fails).
fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("fishrl_flow_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Removes a passing test's directory (and the per-process parent once empty) at the end of the test.
struct Cleanup {
  fs::path dir;
  ~Cleanup() {
    if (::testing::Test::HasFailure()) return;
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::remove(dir.parent_path(), ec);  // only if empty: other tests of this process may still use it
  }
};

// Width and height from the IHDR chunk, after checking the 8-byte signature; {0, 0} if not a PNG.
std::pair<int, int> png_size(const fs::path& p) {
  const std::string b = slurp(p.string());
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 33 || b.compare(0, 8, std::string(reinterpret_cast<const char*>(sig), 8)) != 0 ||
      b.compare(12, 4, "IHDR") != 0)
    return {0, 0};
  auto be32 = [&](std::size_t o) {
    return int((unsigned char)b[o] << 24 | (unsigned char)b[o + 1] << 16 | (unsigned char)b[o + 2] << 8 |
               (unsigned char)b[o + 3]);
  };
  return {be32(16), be32(20)};
}

// A CSV as columns by header name.
std::map<std::string, std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> names;
  std::map<std::string, std::vector<std::string>> cols;
  auto split = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    for (std::string x; std::getline(ss, x, ',');) v.push_back(x);
    return v;
  };
  if (std::getline(in, line)) names = split(line);
  while (std::getline(in, line)) {
    const auto v = split(line);
    for (std::size_t i = 0; i < names.size() && i < v.size(); ++i) cols[names[i]].push_back(v[i]);
  }
  return cols;
}

// Well-formedness of the XML part of a .vti (everything but the raw appended bytes): tags nest and close,
// attribute values are quoted. Returns the open tags' names in order of appearance.
bool xml_well_formed(const std::string& text, std::vector<std::string>* tags, std::string* why) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  while ((i = text.find('<', i)) != std::string::npos) {
    const std::size_t j = text.find('>', i);
    if (j == std::string::npos) return *why = "unclosed '<'", false;
    std::string t = text.substr(i + 1, j - i - 1);
    i = j + 1;
    if (t.starts_with("?")) continue;
    if (t.starts_with("/")) {
      if (stack.empty() || stack.back() != t.substr(1))
        return *why = "mismatched </" + t.substr(1) + ">", false;
      stack.pop_back();
      continue;
    }
    const bool empty = t.ends_with("/");
    if (empty) t.pop_back();
    const std::string name = t.substr(0, t.find(' '));
    std::size_t quotes = 0;
    for (char c : t) quotes += c == '"';
    if (quotes % 2) return *why = "unbalanced quotes in <" + name + ">", false;
    tags->push_back(t);
    if (!empty) stack.push_back(name);
  }
  if (!stack.empty()) return *why = "unclosed <" + stack.back() + ">", false;
  return true;
}

}  // namespace

TEST(FlowTool, WritesEveryFileWithValidPicturesAndASummary) {
  const fs::path dir = scratch("gait");
  const Cleanup cleanup{dir};
  const auto e = exec(
      kBin + "/fishrl-flow --config " + kConfig + " --gait " + kGait + " --out-dir " + dir.string(), dir);
  ASSERT_EQ(e.status, 0) << e.err;
  std::printf("%s", e.out.c_str());
  // St: the env's own figure (its DFT of the motion) or omega / 2 pi = 1.4992; either way near 1.5.
  const std::size_t st = e.out.find("\"st\":");
  ASSERT_NE(st, std::string::npos);
  EXPECT_NEAR(std::stod(e.out.substr(st + 5)), 9.42 / (2 * 3.14159265358979), 0.03);
  for (const char* key : {"\"ct\":", "\"cl\":", "\"cp\":", "\"eta\":", "\"return\":", "\"steps\":200",
                          "\"files\":", "\"period_source\":\"gait omega\"", "\"passes\":1"})
    EXPECT_NE(e.out.find(key), std::string::npos) << key;
  for (const char* f : {"wake_profiles.csv", "energy_per_link.csv", "energy_per_link_period.csv",
                        "midline.csv", "motion.csv"})
    EXPECT_GT(fs::file_size(dir / f), 100u) << f;
  int images = 0;
  for (const auto& p : fs::directory_iterator(dir))
    if (p.path().filename().string().starts_with("vorticity_t")) {
      ++images;
      // 96 x 48 cells at 10 pixels per cell, plus the colour bar.
      const auto [w, h] = png_size(p.path());
      EXPECT_EQ(h, 480) << p.path();
      EXPECT_GT(w, 960) << p.path();
      EXPECT_LT(w, 1100) << p.path();
    }
  EXPECT_EQ(images, 4);
  if (e.out.find("\"line_plots\":true") != std::string::npos) {
    for (const char* f : {"wake_profiles.png", "energy_per_link.png", "midline.png"}) {
      const auto [w, h] = png_size(dir / f);
      EXPECT_GT(w, 300) << f;
      EXPECT_GT(h, 200) << f;
    }
  } else {
    EXPECT_NE(e.err.find("PNG line plots skipped"), std::string::npos) << e.err;
  }
  // The CSVs at full precision keep the energy bookkeeping exact: x + y + rot = total per link and step.
  auto en = read_csv(dir / "energy_per_link.csv");
  ASSERT_EQ(en["step"].size(), 67u);
  for (int k = 1; k <= 3; ++k)
    for (std::size_t r = 0; r < en["step"].size(); ++r) {
      auto v = [&](const char* part) {
        return std::stod(en[std::string("dWdt_") + part + "_" + std::to_string(k)][r]);
      };
      EXPECT_NEAR(v("x") + v("y") + v("rot"), v("total"), 1e-12);
    }
  auto wake = read_csv(dir / "wake_profiles.csv");
  EXPECT_EQ(wake["y"].size(), 48u);
  EXPECT_EQ(wake.count("u_3L"), 1u);
  auto mid = read_csv(dir / "midline.csv");
  EXPECT_EQ(mid["node"].size(), 4u * 67u);
}

TEST(EpisodeTool, SnapshotsAreVtiAndPngAtTheRequestedTimes) {
  const fs::path dir = scratch("snap");
  const Cleanup cleanup{dir};
  const auto e = exec(kBin + "/fishrl-episode --config " + kConfig + " --gait " + kGait +
                          " --snapshots 0.5,1.5 --out-dir " + dir.string(),
                      dir);
  ASSERT_EQ(e.status, 0) << e.err;
  // The JSON the integration test reads is unchanged up to its end; snapshots are appended.
  EXPECT_NE(e.out.find("\"steps\":200,\"early_stop\":null,\"wall_s\":"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("snapshot_t1.50.vti"), std::string::npos) << e.out;
  for (const char* t : {"0.50", "1.50"}) {
    const fs::path vti = dir / (std::string("snapshot_t") + t + ".vti");
    const std::string text = slurp(vti.string());
    const std::size_t raw = text.find("<AppendedData encoding=\"raw\">");
    ASSERT_NE(raw, std::string::npos);
    const std::size_t tail = text.rfind("</AppendedData>");
    ASSERT_NE(tail, std::string::npos);
    // The raw bytes sit between the '_' marker and the closing tag; the rest must be XML.
    const std::string xml = text.substr(0, raw + 29) + "\n" + text.substr(tail);
    std::vector<std::string> tags;
    std::string why;
    EXPECT_TRUE(xml_well_formed(xml, &tags, &why)) << why;
    bool extent = false;
    for (const auto& tag : tags)
      if (tag.starts_with("ImageData"))
        extent = tag.find("WholeExtent=\"0 96 0 48 0 1\"") != std::string::npos;
    EXPECT_TRUE(extent) << "no ImageData with the 96 x 48 extent";
    // Four float32 cell arrays (velocity has 3 components), each with its 8-byte size header.
    const std::size_t cells = 96 * 48, bytes = 8 * 4 + 4 * cells * (3 + 1 + 1 + 1);
    EXPECT_EQ(tail - (raw + 31), bytes + 3) << "appended block size";  // after "\n_", before "\n  "
    const auto [w, h] = png_size(dir / (std::string("snapshot_t") + t + ".png"));
    EXPECT_EQ(h, 48 * 7);
    EXPECT_GE(w, 96 * 7);
  }
}

TEST(FlowTool, ACheckpointOrAWeightsFileDrivesTheEpisode) {
  const fs::path dir = scratch("ckpt");
  const Cleanup cleanup{dir};
  fishrl::RunConfig cfg = fishrl::load_config_file(kConfig);
  fishrl::ppo::PpoLearner L(fishrl::learner_options(cfg));
  const std::string ckpt = L.save_checkpoint((dir / "run").string());
  const std::string blob = (dir / "weights.frw").string();
  fishrl::ppo::write_file_atomic(blob, L.weights_blob());
  std::string first_json;
  for (const std::string& p : {ckpt, (dir / "run").string(), blob}) {
    const fs::path out = dir / ("out" + std::to_string(&p - &ckpt));
    const auto e = exec(kBin + "/fishrl-flow --no-line-plots --config " + kConfig + " --checkpoint " + p +
                            " --out-dir " + out.string(),
                        out);
    ASSERT_EQ(e.status, 0) << p << "\n" << e.err;
    EXPECT_NE(e.out.find("\"passes\":2"), std::string::npos)
        << e.out;  // the period is known only after a pass
    EXPECT_NE(e.out.find("\"steps\":200"), std::string::npos) << e.out;
    EXPECT_TRUE(fs::exists(out / "energy_per_link_period.csv"));
    // All three forms hold the same weights: the same deterministic episode.
    const std::string ct = e.out.substr(0, e.out.find(",\"policy\""));
    if (first_json.empty()) first_json = ct;
    EXPECT_EQ(ct, first_json) << p;
  }
  const auto ep = exec(kBin + "/fishrl-episode --config " + kConfig + " --checkpoint " + ckpt, dir / "ep");
  ASSERT_EQ(ep.status, 0) << ep.err;
  EXPECT_NE(ep.out.find("\"steps\":200"), std::string::npos) << ep.out;
}

TEST(FlowTool, BadInputIsRefusedWithTheOptionNamed) {
  const fs::path dir = scratch("bad");
  const Cleanup cleanup{dir};
  const std::string flow = kBin + "/fishrl-flow --config " + kConfig + " --out-dir " + dir.string() + "/o ";
  const std::string ep = kBin + "/fishrl-episode --config " + kConfig + " ";
  const std::string garbage = (dir / "garbage.fishckpt").string();
  std::ofstream(garbage) << "not a checkpoint at all";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {flow + "--gait 0,0.01,0.03,0,9.42,0,0,1.5708", "--gait"},
      {flow + "--gait 0,0.01,0.03,0,x,0,0,1.5708,0", "--gait"},
      {flow + "--gait " + kGait + " --times 1,-0.5", "--times"},
      {flow + "--gait " + kGait + " --times 1,abc", "--times"},
      {flow + "--gait " + kGait + " --times 9", "--times"},
      {flow + "--checkpoint " + dir.string() + "/missing.fishckpt", "--checkpoint"},
      {flow + "--checkpoint " + garbage, "--checkpoint"},
      {flow, "--gait"},
      {kBin + "/fishrl-flow --config " + dir.string() + "/none.pbtxt --gait " + kGait, "--config"},
      {ep + "--gait " + kGait + " --snapshots -1", "--snapshots"},
      {ep + "--gait " + kGait + " --snapshots 1,2,3", "--snapshots"},
      {ep + "--gait " + kGait + " --snapshots 1 --out-dir " + garbage, "--out-dir"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto e = exec(cases[i].first, dir / std::to_string(i));
    EXPECT_EQ(e.status, 1) << cases[i].first << "\n" << e.err;
    EXPECT_NE(e.err.find(cases[i].second), std::string::npos) << cases[i].first << "\n" << e.err;
  }
}

// fishrl-episode --threads 2 prints the numbers of --threads 1, the per-step CSV (observations with the
// pressure sensors, rewards, forces, power parts) byte for byte too. At 32 cells per L*, where the finest
// grid's loops run on the threads (the 16-cell grid stays below FlowParams::parallel_min_cells), and with
// the spin-up cache off, so each run spins its own flow up on its own threads.
TEST(EpisodeTool, TwoThreadsPrintTheNumbersOfOne) {
  const fs::path dir = scratch("threads");
  const Cleanup cleanup{dir};
  std::string out[2], csv[2];
  for (int t = 1; t <= 2; ++t) {
    const fs::path run = dir / std::to_string(t);
    const auto e = exec("FISHRL_CACHE_DIR= " + kBin + "/fishrl-episode --config " + kConfig +
                            " --resolution 32 --gait " + kGait + " --threads " + std::to_string(t) +
                            " --csv " + (run / "steps.csv").string(),
                        run);
    ASSERT_EQ(e.status, 0) << e.err;
    out[t - 1] = std::regex_replace(e.out, std::regex("\"wall_s\":[-0-9.e]+"), "\"wall_s\":_");
    csv[t - 1] = slurp((run / "steps.csv").string());
  }
  EXPECT_NE(out[0].find("\"steps\":200,\"early_stop\":null"), std::string::npos) << out[0];
  EXPECT_NE(out[0].find("\"resolution\":32"), std::string::npos) << out[0];
  EXPECT_EQ(out[0].find("\"ct\":0,"), std::string::npos) << out[0];  // a real episode, not an empty one
  EXPECT_EQ(out[0], out[1]);
  EXPECT_GT(csv[0].size(), 10000u);
  EXPECT_TRUE(csv[0] == csv[1]) << "the per-step CSVs differ";
}

// A bad --threads is refused by every tool that has the option, naming it (CLI11's exit code, no crash).
TEST(ThreadsOption, BadCountsAreRefusedWithTheOptionNamed) {
  const fs::path dir = scratch("bad_threads");
  const Cleanup cleanup{dir};
  const std::vector<std::string> tools = {
      kBin + "/fishrl-episode --config " + kConfig + " --gait " + kGait,
      kBin + "/fishrl-flow --config " + kConfig + " --gait " + kGait + " --out-dir " + (dir / "o").string(),
      kBin + "/fishrl-validate poisson", kBin + "/fishrl-worker --connect tcp://127.0.0.1:9"};
  int i = 0;
  for (const auto& tool : tools)
    for (const char* n : {"0", "-1", "257", "two"}) {
      const auto e = exec(tool + " --threads=" + n, dir / std::to_string(i++));
      EXPECT_NE(e.status, 0) << tool << " --threads=" << n;
      EXPECT_NE(e.status, -1) << tool << " --threads=" << n;
      EXPECT_NE(e.err.find("--threads"), std::string::npos) << tool << " --threads=" << n << "\n" << e.err;
    }
}
