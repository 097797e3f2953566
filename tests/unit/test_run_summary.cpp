// The pipeline's summary: both force conventions in the table, the refinement check that says whether the
// PPO final still beats the best trig gait on a finer grid (a result counts only where it survives), and
// summary.json as a JSON reader sees it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "run_summary.h"

using namespace fishrl;
namespace fs = std::filesystem;

namespace {

EvalResult result(const std::string& label, double ret, double ct, uint32_t resolution) {
  EvalResult r;
  r.label = label, r.what = label + " source", r.ret = ret, r.steps = 200, r.resolution = resolution;
  r.metrics = {{"ct", ct},
               {"eta", ct / 2},
               {"ct_total", ct},
               {"cp_total", 2.0},
               {"eta_total", ct / 2},
               {"ct_pressure", ct + 0.01},
               {"cp_pressure", 2.0},
               {"eta_pressure", (ct + 0.01) / 2}};
  return r;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A fresh run directory for one test, and the config of a run trained on 32 cells.
std::string fresh_dir(const std::string& tag) {
  const auto dir = (fs::temp_directory_path() / ("run-summary-" + tag + std::to_string(getpid()))).string();
  fs::create_directories(dir);
  return dir;
}

RunConfig config_32_cells() {
  RunConfig cfg;
  cfg.set_name("t");
  cfg.mutable_env()->mutable_fish()->set_resolution(32);
  return cfg;
}

}  // namespace

TEST(RunSummary, TheRefinementCheckSaysWhetherThePpoFinalSurvives) {
  const auto dir = fresh_dir("");
  const RunConfig cfg = config_32_cells();
  std::vector<EvalResult> rs = {
      result("best trig gait", 1000, 0.3, 0), result("BC start", 500, 0.2, 0),
      result("PPO final", 1500, 0.5, 0),      result("best trig gait", 1900, 0.45, 64),
      result("PPO final", 1700, 0.4, 64),     result("best trig gait", 2000, 0.5, 128),
      result("PPO final", 2100, 0.55, 128)};
  write_run_summary(dir, cfg, rs, {});
  const std::string md = slurp(dir + "/summary.md");
  EXPECT_NE(md.find("PPO final against the best trig gait: return +500.00 (better)"), std::string::npos)
      << md;
  EXPECT_NE(md.find("## Refinement check"), std::string::npos) << md;
  EXPECT_NE(
      md.find("At 64 cells per L*: PPO final against the best trig gait: return -200.00 (NOT better: does "
              "not survive)"),
      std::string::npos)
      << md;
  EXPECT_NE(
      md.find("At 128 cells per L*: PPO final against the best trig gait: return +100.00 (better: survives)"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| PPO final | 64 | 1700.00 | 0.4000 |"), std::string::npos) << md;
  // The front's verdict beside the return's: higher C_T and eta dominate, lower both are dominated.
  EXPECT_NE(md.find("(better), C_T +0.2000, eta +0.1000; on (C_T, eta) it dominates the gait."),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("C_T -0.0500, eta -0.0250; on (C_T, eta) the gait dominates it."), std::string::npos)
      << md;
  // Both conventions in the main table: with the viscous force and from the pressure alone.
  EXPECT_NE(md.find("| PPO final | 1500.00 | 0.5000 | 2.0000 | 0.2500 | 0.5100 | 2.0000 | 0.2550 |"),
            std::string::npos)
      << md;
  // A final that stops early on the finer grid is no swimmer there, whatever its return.
  rs.back().early_stop = "flow: velocity-limit", rs.back().steps = 90;
  write_run_summary(dir, cfg, rs, {});
  EXPECT_NE(
      slurp(dir + "/summary.md")
          .find("At 128 cells per L*: the PPO final stopped early (flow: velocity-limit, after 90 steps): it "
                "does not survive."),
      std::string::npos);
  const std::string csv = slurp(dir + "/summary.csv");
  EXPECT_NE(csv.find("fine_resolution,fine_gait_return"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",0.51,0.255,64,1900,0.45,0.225,1700,0.4,0.2,-,-200,best trig "
                     "gait,1900,0.45,0.225,-200,,,,,,,,,,\n"),
            std::string::npos)
      << csv;
  const std::string js = slurp(dir + "/summary.json");
  EXPECT_NE(js.find("\"refined\":[{\"resolution\":64,"), std::string::npos) << js;
  fs::remove_all(dir);
}

TEST(RunSummary, OnAFinerGridTheBestOfTheSearchsTopGaitsIsTheBaseline) {
  // The search's second gait leads at 64 cells: the final beats the training grid's best gait there but not
  // the runner-up, and the summary says both. At 128 cells the training grid's best leads again; a gait that
  // stops early never leads, however high its return.
  const auto dir = fresh_dir("top-");
  const RunConfig cfg = config_32_cells();
  EvalResult stopped = result("trig gait (rank 3)", 9000, 0.9, 128);
  stopped.early_stop = "links folding", stopped.steps = 50;
  std::vector<EvalResult> rs = {result("best trig gait", 1000, 0.3, 0),
                                result("PPO final", 1500, 0.5, 0),
                                result("best trig gait", 1900, 0.45, 64),
                                result("trig gait (rank 2)", 2300, 0.6, 64),
                                result("trig gait (rank 3)", 1200, 0.2, 64),
                                result("PPO final", 2000, 0.4, 64),
                                result("best trig gait", 2000, 0.5, 128),
                                result("trig gait (rank 2)", 1800, 0.4, 128),
                                stopped,
                                result("PPO final", 2100, 0.55, 128)};
  write_run_summary(dir, cfg, rs, {});
  const std::string md = slurp(dir + "/summary.md");
  EXPECT_NE(
      md.find("At 64 cells per L*: PPO final against the best trig gait: return +100.00 (better: survives)"),
      std::string::npos)
      << md;
  EXPECT_NE(
      md.find("At 64 cells per L*: of the search's best 3 gaits, trig gait (rank 2) leads there (trig gait "
              "(rank 2) source: return 2300.00); PPO final against it: return -300.00 (NOT better: does not "
              "survive), C_T -0.2000, eta -0.1000; on (C_T, eta) the gait dominates it."),
      std::string::npos)
      << md;
  EXPECT_NE(
      md.find("At 128 cells per L*: the training grid's best gait is still the best of the search's best 3 "
              "there."),
      std::string::npos)
      << md;
  // The ranks' rows follow the best gait's in the refinement table, grid by grid.
  const size_t best64 = md.find("| best trig gait | 64 |"), rank2 = md.find("| trig gait (rank 2) | 64 |"),
               bc_or_final = md.find("| PPO final | 64 |");
  ASSERT_NE(rank2, std::string::npos) << md;
  EXPECT_LT(best64, rank2);
  EXPECT_LT(rank2, bc_or_final);
  const std::string csv = slurp(dir + "/summary.csv");
  EXPECT_NE(
      csv.find(",fine_best_gait,fine_best_gait_return,fine_best_gait_ct,fine_best_gait_eta,"
               "fine_ppo_minus_best_gait,fine_best_checkpoint,fine_best_checkpoint_return,opt_gait_return,"
               "opt_gait_ct,opt_gait_eta,ppo_minus_opt_gait,fine_opt_gait_return,fine_opt_gait_ct,"
               "fine_opt_gait_eta,fine_ppo_minus_opt_gait\n"),
      std::string::npos)
      << csv;
  EXPECT_NE(csv.find(",-,100,trig gait (rank 2),2300,0.6,0.3,-300,,,,,,,,,,\n"), std::string::npos) << csv;
  fs::remove_all(dir);
}

TEST(RunSummary, PposNextBestCheckpointsShowWhetherThePickHoldsOnTheFinerGrid) {
  // job.refine_checkpoints 3: at 64 cells the training grid's third checkpoint leads, which the summary says
  // beside the PPO final's verdict (the pick's, not the finer grid's best); at 128 the final leads again. A
  // checkpoint that stops early never leads.
  const auto dir = fresh_dir("ckpts-");
  const RunConfig cfg = config_32_cells();
  auto ck = [](const char* label, double ret, uint32_t res, const char* what) {
    EvalResult r = result(label, ret, 0.4, res);
    r.what = what;
    return r;
  };
  EvalResult stopped = ck("PPO checkpoint (rank 2)", 9000, 128, "ckpt_40");
  stopped.early_stop = "links folding", stopped.steps = 50;
  std::vector<EvalResult> rs = {result("best trig gait", 1000, 0.3, 0),
                                ck("PPO final", 1500, 0, "ckpt_50"),
                                ck("PPO checkpoint (rank 2)", 1400, 0, "ckpt_40"),
                                ck("PPO checkpoint (rank 3)", 1300, 0, "ckpt_30"),
                                result("best trig gait", 1900, 0.45, 64),
                                ck("PPO final", 1800, 64, "ckpt_50"),
                                ck("PPO checkpoint (rank 2)", 1700, 64, "ckpt_40"),
                                ck("PPO checkpoint (rank 3)", 2100, 64, "ckpt_30"),
                                result("best trig gait", 2000, 0.5, 128),
                                ck("PPO final", 2100, 128, "ckpt_50"),
                                stopped,
                                ck("PPO checkpoint (rank 3)", 2050, 128, "ckpt_30")};
  write_run_summary(dir, cfg, rs, {});
  const std::string md = slurp(dir + "/summary.md");
  EXPECT_NE(
      md.find("At 64 cells per L*: PPO final against the best trig gait: return -100.00 (NOT better: does "
              "not survive)"),
      std::string::npos)
      << md;
  EXPECT_NE(
      md.find("At 64 cells per L*: of PPO's best 3 checkpoints on the training grid, PPO checkpoint (rank "
              "3) leads there (ckpt_30: return 2100.00, +300.00 against the PPO final); the verdict above "
              "is the PPO final's, picked at 32 cells."),
      std::string::npos)
      << md;
  EXPECT_NE(
      md.find("At 128 cells per L*: the PPO final is still the best of PPO's best 3 checkpoints there."),
      std::string::npos)
      << md;
  // In the refinement table the ranks follow the final, the training grid's row first.
  const size_t final32 = md.find("| PPO final | 32 |"),
               rank2_32 = md.find("| PPO checkpoint (rank 2) | 32 |"),
               rank2_64 = md.find("| PPO checkpoint (rank 2) | 64 |"),
               rank3_128 = md.find("| PPO checkpoint (rank 3) | 128 |");
  ASSERT_NE(rank2_32, std::string::npos) << md;
  ASSERT_NE(rank3_128, std::string::npos) << md;
  EXPECT_LT(final32, rank2_32);
  EXPECT_LT(rank2_32, rank2_64);
  const std::string csv = slurp(dir + "/summary.csv");
  EXPECT_NE(csv.find(",PPO checkpoint (rank 3),2100,,,,,,,,\n"), std::string::npos) << csv;
  fs::remove_all(dir);
}

TEST(RunSummary, SummaryJsonParsesWithEveryFieldAndAnyName) {
  const auto dir = (fs::temp_directory_path() / ("run-summary-json-" + std::to_string(getpid()))).string();
  fs::create_directories(dir);
  RunConfig cfg;
  const std::string name = "a \"quoted\" name\\with a backslash\nand a newline";
  cfg.set_name(name);
  cfg.mutable_env()->mutable_fish()->set_resolution(32);
  cfg.mutable_env()->mutable_fish()->set_alpha(0.25);
  std::vector<EvalResult> rs = {result("best trig gait", 1000, 0.3, 0), result("PPO final", 1500, 0.5, 0),
                                result("PPO final", 1700, 0.4, 64)};
  rs[1].what = "runs/\"x\"/ckpt_000000003.fishckpt";
  rs[1].early_stop = "flow: \"velocity\"\nlimit";
  EvalResult failed;
  failed.label = "BC start", failed.what = "bc\\dir", failed.failed = "evaluation failed: \"no\" episode";
  rs.push_back(failed);
  write_run_summary(dir, cfg, rs, {{"gait search", 12.5}, {"PPO", 30}});
  const auto js = nlohmann::json::parse(slurp(dir + "/summary.json"));
  EXPECT_EQ(js["name"], name);
  EXPECT_DOUBLE_EQ(js["alpha"].get<double>(), 0.25);
  ASSERT_EQ(js["results"].size(), 3u);
  EXPECT_EQ(js["results"][0]["label"], "best trig gait");
  EXPECT_DOUBLE_EQ(js["results"][0]["return"].get<double>(), 1000);
  EXPECT_EQ(js["results"][0]["steps"], 200);
  EXPECT_TRUE(js["results"][0]["early_stop"].is_null());
  EXPECT_DOUBLE_EQ(js["results"][0]["ct"].get<double>(), 0.3);
  EXPECT_EQ(js["results"][1]["what"], rs[1].what);
  EXPECT_EQ(js["results"][1]["early_stop"], rs[1].early_stop);
  EXPECT_EQ(js["results"][2]["failed"], failed.failed);
  EXPECT_EQ(js["results"][2]["what"], "bc\\dir");
  EXPECT_FALSE(js["results"][2].contains("return"));
  ASSERT_EQ(js["refined"].size(), 1u);
  EXPECT_EQ(js["refined"][0]["resolution"], 64);
  EXPECT_DOUBLE_EQ(js["refined"][0]["result"]["return"].get<double>(), 1700);
  EXPECT_EQ(js["final_eval"]["label"], "PPO final");
  EXPECT_EQ(js["best_gait"]["label"], "best trig gait");
  EXPECT_FALSE(js.contains("bc_start"));  // a failed evaluation has no numbers to compare
  EXPECT_DOUBLE_EQ(js["stages"]["gait search"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(js["stages"]["PPO"].get<double>(), 30);
  // deploy/figures.sh reads the final policy with a pattern: label, then what, on one line.
  const std::string text = slurp(dir + "/summary.json");
  EXPECT_NE(text.find("\"final_eval\":{\"label\":\"PPO final\",\"what\":"), std::string::npos) << text;
  EXPECT_EQ(text.find('\n'), text.size() - 1) << "one line";
  fs::remove_all(dir);
}

TEST(RunSummary, TheEqualBudgetGaitIsASecondBaselineOnEveryGrid) {
  // job.gait_search.optimiser: the best of the search and its optimiser beside the search's own best; the
  // refined baseline of the search's best gaits (fine_best_gait) stays the first stage's.
  const auto dir = fresh_dir("equal-");
  const RunConfig cfg = config_32_cells();
  std::vector<EvalResult> rs = {result("best trig gait", 1000, 0.3, 0),
                                result("best trig gait (equal budget)", 1400, 0.45, 0),
                                result("PPO final", 1500, 0.5, 0),
                                result("best trig gait", 1900, 0.45, 64),
                                result("best trig gait (equal budget)", 2000, 0.5, 64),
                                result("PPO final", 1700, 0.4, 64)};
  write_run_summary(dir, cfg, rs, {});
  const std::string md = slurp(dir + "/summary.md");
  EXPECT_NE(md.find("| best trig gait (equal budget) | 1400.00 | 0.4500 |"), std::string::npos) << md;
  EXPECT_NE(
      md.find("PPO final against the best trig gait (equal budget): return +100.00 (better), C_T +0.0500"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("At 64 cells per L*: PPO final against the best trig gait (equal budget): return -300.00 "
                    "(NOT better: does not survive)"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| best trig gait (equal budget) | 64 | 2000.00 |"), std::string::npos) << md;
  const std::string csv = slurp(dir + "/summary.csv");
  EXPECT_NE(csv.find(",best trig gait,1900,0.45,0.225,-200,,,1400,0.45,0.225,100,2000,0.5,0.25,-300\n"),
            std::string::npos)
      << csv;
  const auto js = nlohmann::json::parse(slurp(dir + "/summary.json"));
  EXPECT_DOUBLE_EQ(js["best_gait_equal_budget"]["return"].get<double>(), 1400);
  // A search without the optimiser: the row says so, the columns stay empty.
  EvalResult none;
  none.label = "best trig gait (equal budget)", none.what = "-";
  none.failed = "no equal-budget search: runs/x/gaits.csv has no optimiser rows (job.gait_search.optimiser)";
  rs = {result("best trig gait", 1000, 0.3, 0), none, result("PPO final", 1500, 0.5, 0)};
  write_run_summary(dir, cfg, rs, {});
  EXPECT_NE(slurp(dir + "/summary.md").find("| best trig gait (equal budget) | - | - |"), std::string::npos);
  EXPECT_EQ(slurp(dir + "/summary.md").find("against the best trig gait (equal budget)"), std::string::npos);
  EXPECT_NE(slurp(dir + "/summary.csv").find(",,,,,,,,,,\n"), std::string::npos)
      << slurp(dir + "/summary.csv");
  fs::remove_all(dir);
}
