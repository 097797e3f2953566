// gaits.csv: exact round trip, a torn last line from a crash, a damaged line, a file of another search,
// and the episode ids of the best gaits for BC.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "config_load.h"
#include "gaits_csv.h"

using namespace fishrl;
namespace fs = std::filesystem;

namespace {

std::string tmp_path(const std::string& name) {
  return (fs::temp_directory_path() / (name + "-" + std::to_string(getpid()) + ".csv")).string();
}

GaitList grid_list(double tail_max, const std::string& phases = "") {
  const auto cfg = parse_config_text(
      "env { fish {} } job { mode: GAITS gait_search { amplitude { min: 0 max: 0 } amplitude { min: 0.01 "
      "max: 0.01 } "
      "amplitude { min: 0.01 max: " +
          std::to_string(tail_max) +
          " points: 3 } amplitude { min: 0 max: 0 } omega { min: 6.2832 max: 12.5664 points: 2 } " + phases +
          " } }",
      "t.pbtxt");
  return gait_list(cfg.job().gait_search());
}

std::vector<Gait> grid(double tail_max) { return grid_list(tail_max).gaits; }

GaitResult result(const Gait& g, double ct, double eta, double ret, uint64_t episode, std::string stop = "") {
  GaitResult r;
  r.gait = g;
  r.ct = ct;
  r.cl = -0.1;
  r.cp = ct / (eta == 0 ? 1 : eta);
  r.eta = eta;
  r.st = g.omega / 6.283185307179586;
  r.ret = ret;
  r.steps = stop.empty() ? 200 : 57;
  r.early_stop = std::move(stop);
  r.episode_id = episode;
  return r;
}

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc | std::ios::binary);
  out << text;
}

std::string file_text(const std::vector<GaitResult>& rows) {
  std::string t = std::string(kGaitsCsvHeader) + "\n";
  for (const auto& r : rows) t += gaits_csv_row(r) + "\n";
  return t;
}

}  // namespace

TEST(GaitsCsv, RoundTripIsExact) {
  const auto g = grid(0.03);
  ASSERT_EQ(g.size(), 6u);
  const auto p = tmp_path("gaits-rt");
  std::vector<GaitResult> rows = {result(g[3], 0.1234567890123456789, 0.1 / 3, -12.5, 44),
                                  result(g[0], -0.02, -0.01, -3, 7, "link 3 angle, beyond limit\n")};
  write(p, file_text(rows));
  const auto csv = read_gaits_csv(p);
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_FALSE(csv.torn_tail);
  EXPECT_EQ(csv.complete_bytes, fs::file_size(p));
  const auto& r = csv.rows[0];
  EXPECT_EQ(r.gait.index, 3u);
  EXPECT_EQ(r.gait.amplitude, g[3].amplitude);  // bit-exact
  EXPECT_EQ(r.gait.omega, g[3].omega);
  EXPECT_EQ(r.ct, 0.1234567890123456789);
  EXPECT_EQ(r.eta, 0.1 / 3);
  EXPECT_EQ(r.episode_id, 44u);
  EXPECT_EQ(r.line, 2);
  EXPECT_EQ(csv.rows[1].early_stop, "link 3 angle; beyond limit ");  // no comma, no line break
  EXPECT_FALSE(csv.rows[1].performance().usable);
  const auto done = match_results(csv, grid_list(0.03), p).done;
  EXPECT_EQ(done[3], &csv.rows[0]);
  EXPECT_EQ(done[0], &csv.rows[1]);
  EXPECT_EQ(done[1], nullptr);
  fs::remove(p);
}

TEST(GaitsCsv, TornLastLineIsDroppedAndReported) {
  const auto g = grid(0.03);
  const auto p = tmp_path("gaits-torn");
  const std::string whole = file_text({result(g[0], 0.1, 0.2, -1, 1), result(g[1], 0.2, 0.1, -2, 2)});
  const std::string full_row = gaits_csv_row(result(g[2], 0.3, 0.05, -3, 3));
  // Cut the third row at every length, as a crash might: the first two rows always survive.
  for (size_t cut = 0; cut < full_row.size() + 1; ++cut) {
    write(p, whole + full_row.substr(0, cut));
    const auto csv = read_gaits_csv(p);
    ASSERT_EQ(csv.rows.size(), 2u) << cut;
    EXPECT_EQ(csv.torn_tail, cut > 0) << cut;
    EXPECT_EQ(csv.complete_bytes, whole.size()) << cut;
  }
  // A header cut short is a torn tail of an empty file.
  write(p, std::string(kGaitsCsvHeader).substr(0, 20));
  const auto csv = read_gaits_csv(p);
  EXPECT_TRUE(csv.rows.empty());
  EXPECT_TRUE(csv.torn_tail);
  EXPECT_EQ(csv.complete_bytes, 0u);
  EXPECT_TRUE(read_gaits_csv(tmp_path("gaits-missing")).rows.empty());
  fs::remove(p);
}

TEST(GaitsCsv, DamagedLineOrHeaderNamesFileAndLine) {
  const auto g = grid(0.03);
  const auto p = tmp_path("gaits-bad");
  write(p, file_text({result(g[0], 0.1, 0.2, -1, 1)}) + "1,0,0.01\n" +
               gaits_csv_row(result(g[1], 0, 0, 0, 2)) + "\n");
  try {
    read_gaits_csv(p);
    FAIL() << "damaged line accepted";
  } catch (const GaitsCsvError& e) {
    EXPECT_NE(std::string(e.what()).find(p + ":3:"), std::string::npos) << e.what();
  }
  write(p, "a,b,c\n");
  EXPECT_THROW(read_gaits_csv(p), GaitsCsvError);
  fs::remove(p);
}

TEST(GaitsCsv, AnotherSearchIsDetected) {
  const auto old_list = grid_list(0.03), new_list = grid_list(0.02);
  const auto& old_grid = old_list.gaits;
  const auto p = tmp_path("gaits-other");
  // Gait 0 is the same in both grids (tail amplitude 0.01), gait 2 is not (0.02 vs 0.015).
  write(p, file_text({result(old_grid[0], 0.1, 0.2, -1, 1), result(old_grid[2], 0.2, 0.1, -2, 2)}));
  const auto csv = read_gaits_csv(p);
  EXPECT_NO_THROW(match_results(csv, old_list, p));
  try {
    match_results(csv, new_list, p);
    FAIL() << "mismatched config accepted";
  } catch (const GaitsCsvError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(p + ":3: gait 2"), std::string::npos) << m;
    EXPECT_NE(m.find("another job.gait_search"), std::string::npos) << m;
  }
  // An index beyond the new search.
  GaitList shorter = old_list;
  shorter.gaits.resize(2);
  shorter.listed = 2;
  EXPECT_THROW(match_results(csv, shorter, p), GaitsCsvError);
  fs::remove(p);
}

TEST(GaitsCsv, BestGaitResults) {
  const auto ids = [](const std::vector<GaitResult>& rows) {
    std::vector<uint64_t> v;
    for (const auto& r : rows) v.push_back(r.episode_id);
    return v;
  };
  const auto g = grid(0.03);
  const auto p = tmp_path("gaits-best");
  write(p, file_text({result(g[0], 0.10, 0.30, -5, 11), result(g[1], 0.20, 0.20, -1, 12),
                      result(g[2], -0.1, 0.90, 3, 13), result(g[3], 0.30, 0.10, -2, 14),
                      result(g[4], 0.90, 0.90, 99, 15, "links folding")}));
  EXPECT_EQ(ids(best_gait_results(p, GaitRank::kReturn, 2)), (std::vector<uint64_t>{13, 12}));
  EXPECT_EQ(ids(best_gait_results(p, GaitRank::kCt, 1)), (std::vector<uint64_t>{14}));
  EXPECT_EQ(ids(best_gait_results(p, GaitRank::kEta, 5)), (std::vector<uint64_t>{11, 12, 14}));
  EXPECT_THROW(best_gait_results(tmp_path("gaits-none"), GaitRank::kCt, 1), GaitsCsvError);
  fs::remove(p);
}

TEST(GaitsCsv, WriteWholeFileReplacesAtomically) {
  const auto g = grid(0.03);
  const auto p = tmp_path("gaits-front");
  const auto a = result(g[0], 0.1, 0.2, -1, 1), b = result(g[5], 0.2, 0.1, -2, 2);
  write_gaits_file(p, {&a, &b});
  write_gaits_file(p, {&b});
  const auto csv = read_gaits_csv(p);
  ASSERT_EQ(csv.rows.size(), 1u);
  EXPECT_EQ(csv.rows[0].gait.index, 5u);
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  fs::remove(p);
}

TEST(GaitsCsv, RowsWrittenBeforeCanonicalFormsStillMatch) {
  // p1 in -pi .. 0 on A1 = 0 (points 2): indices 1, 3, ... repeat 0, 2, ...; p3 = -1 wraps to 2 pi - 1.
  const std::string phases =
      "phase { min: -3.141592653589793 max: 0 points: 2 } phase { min: 0 max: 0 } phase { min: -1 max: -1 } "
      "phase { min: 0 max: 0 }";
  const auto l = grid_list(0.03, phases);
  ASSERT_EQ(l.listed, 12u);
  ASSERT_EQ(l.gaits.size(), 6u);
  EXPECT_EQ(l.gaits[1].index, 2u);
  // An old run dir's rows: raw phases, at kept and at skipped indices.
  auto raw = [&](uint64_t index, double p1) {
    Gait g = l.gaits[l.position(l.kept_index(index))];
    g.index = index;
    g.phase[0] = p1;
    g.phase[2] = -1;
    return g;
  };
  const auto p = tmp_path("gaits-legacy");
  write(p, file_text({result(raw(0, -3.141592653589793), 0.1, 0.2, -1, 1), result(raw(1, 0), 0.1, 0.2, -1, 2),
                      result(raw(2, -3.141592653589793), 0.2, 0.1, -2, 3)}));
  const auto csv = read_gaits_csv(p);
  const auto m = match_results(csv, l, p);
  EXPECT_EQ(m.repeat_rows, 1u);
  EXPECT_EQ(m.done[0], &csv.rows[0]);
  EXPECT_EQ(m.done[1], &csv.rows[2]);
  EXPECT_EQ(m.done[2], nullptr);
  // A row at a skipped index that is not the gait it would repeat: another search.
  Gait other = raw(3, 0);
  other.amplitude[2] = 0.025;
  write(p, file_text({result(other, 0.1, 0.2, -1, 1)}));
  try {
    match_results(read_gaits_csv(p), l, p);
    FAIL() << "mismatched repeat accepted";
  } catch (const GaitsCsvError& e) {
    EXPECT_NE(std::string(e.what()).find("(as gait 2, which it repeats)"), std::string::npos) << e.what();
  }
  fs::remove(p);
}

TEST(GaitsCsv, TheStageColumnSaysWhichStageRanAGaitAndOlderFilesReadWithout) {
  const auto g = grid(0.03);
  const auto p = tmp_path("gaits-stage");
  GaitResult a = result(g[0], 0.1, 0.2, 5, 1), b = result(g[1], 0.2, 0.1, 7, 2);
  a.stage = "grid";
  b.gait.index = 6;  // the optimiser's first gait, after the grid's 6
  b.stage = optimiser_stage_tag(3);
  write(p, file_text({a, b}));
  auto csv = read_gaits_csv(p);
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_FALSE(csv.v1);
  EXPECT_EQ(csv.rows[0].stage, "grid");
  EXPECT_FALSE(csv.rows[0].from_optimiser());
  EXPECT_EQ(csv.rows[1].stage, "cmaes 3");
  EXPECT_EQ(optimiser_generation(csv.rows[1].stage), 3u);
  // The optimiser's rows are not the first stage's: not matched against its list, not in BC's ranking.
  EXPECT_EQ(match_results(csv, grid_list(0.03), p).done[0], &csv.rows[0]);
  EXPECT_EQ(best_gait_results(csv, GaitRank::kReturn, 5).size(), 1u);
  EXPECT_EQ(best_gait_results(csv, GaitRank::kReturn, 5, GaitStages::kAll).at(0).episode_id, 2u);
  EXPECT_EQ(first_stage_tag(GaitSearch::SOBOL), "sobol");
  // A file from before the column: 19 fields a row, every row the first stage's.
  std::string old = std::string(kGaitsCsvHeaderV1) + "\n";
  std::string row = gaits_csv_row(result(g[0], 0.1, 0.2, 5, 1));
  old += row.substr(0, row.size() - 1) + "\n";
  write(p, old);
  csv = read_gaits_csv(p);
  EXPECT_TRUE(csv.v1);
  ASSERT_EQ(csv.rows.size(), 1u);
  EXPECT_EQ(csv.rows[0].stage, "");
  EXPECT_FALSE(csv.rows[0].from_optimiser());
  // A stage that names the optimiser without a generation is damage.
  b.stage = "cmaes x";
  write(p, file_text({b}));
  EXPECT_THROW(read_gaits_csv(p), GaitsCsvError);
  b.stage = "cmaes 0";
  write(p, file_text({b}));
  EXPECT_THROW(read_gaits_csv(p), GaitsCsvError);
  fs::remove(p);
}
