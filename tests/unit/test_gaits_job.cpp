// The GAITS job driven through a LeaseTable without sockets: one lease per gait, a lost worker's gait
// reissued, gaits.csv written per gait, a resumed job skipping what is done, pareto.csv at the end, a run
// dir of another search or env refused, a gait that fails every attempt recorded as failed, and the optimiser
// stage after the first (its generations in parallel, resumed mid-generation, the same gaits whatever the
// arrival order); a gaits.csv from before the stage column continues.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "config_load.h"
#include "gaits_csv.h"
#include "gaits_job.h"

using namespace fishrl;
namespace fs = std::filesystem;

namespace {

const char* kConfig = R"(
env { fish { resolution: 16 } max_steps: 10 }
job {
  mode: GAITS
  gait_search {
    amplitude { min: 0 max: 0 }
    amplitude { min: 0.01 max: 0.02 points: 2 }
    amplitude { min: 0.01 max: 0.03 points: 3 }
    amplitude { min: 0 max: 0 }
    omega { min: 6 max: 12 points: 2 }
  }
}
)";

std::string fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  return d.string();
}

std::optional<CompletedEpisode> finish(LeaseTable& t, const std::string& worker, const wire::Lease& lease,
                                       bool die = false);

// A worker that runs the lease it gets: one chunk of one frame, a summary with ct from the tail amplitude.
std::optional<CompletedEpisode> run_one(LeaseTable& t, const std::string& worker, bool die = false) {
  auto l = t.issue(worker, 0, 100);
  if (!l) return std::nullopt;
  return finish(t, worker, *l, die);
}

// Every queued gait leased at once, one worker each, and finished in reverse order: the last lease first.
size_t run_all_backwards(Job& job, LeaseTable& t) {
  std::vector<std::pair<std::string, wire::Lease>> leases;
  // Through a stream, not "r" + to_string: GCC 12's -Wrestrict misfires on the inlined copy (its bug 105329).
  auto name = [&] {
    std::ostringstream o;
    o << 'r' << leases.size();
    return o.str();
  };
  while (auto l = t.issue(name(), 0, 100)) leases.emplace_back(name(), *l);
  for (auto it = leases.rbegin(); it != leases.rend(); ++it)
    job.on_episode(std::move(*finish(t, it->first, it->second)));
  return leases.size();
}

std::optional<CompletedEpisode> finish(LeaseTable& t, const std::string& worker, const wire::Lease& lease,
                                       bool die) {
  const auto* l = &lease;
  wire::FrameChunk c;
  c.set_lease_id(l->lease_id());
  c.set_episode_id(l->spec().episode_id());
  c.set_attempt(l->spec().attempt());
  c.add_frames()->set_step(0);
  EXPECT_EQ(t.on_chunk(worker, c), ChunkVerdict::kAccepted);
  if (die) {
    t.worker_lost(worker, "killed");
    return std::nullopt;
  }
  const auto& g = l->spec().policy().gait();
  wire::EpisodeSummary s;
  s.set_lease_id(l->lease_id());
  s.set_episode_id(l->spec().episode_id());
  s.set_attempt(l->spec().attempt());
  s.set_chunks(1);
  s.set_steps(1);
  s.set_episode_return(-g.amplitude(2));
  (*s.mutable_metrics())["ct"] = g.amplitude(2) * 10 - g.amplitude(1) * 10;
  (*s.mutable_metrics())["cp"] = 1;
  (*s.mutable_metrics())["eta"] = (*s.mutable_metrics())["ct"];
  std::optional<CompletedEpisode> done;
  EXPECT_EQ(t.on_summary(worker, s, &done), ChunkVerdict::kAccepted);
  return done;
}

// A worker whose env throws on the lease it gets: it reports the error, the attempt fails.
void fail_one(LeaseTable& t, const std::string& worker) {
  auto l = t.issue(worker, 0, 100);
  ASSERT_TRUE(l);
  ASSERT_TRUE(t.confirm(worker, l->lease_id()));  // the heartbeat a worker sends as it starts
  t.worker_error(worker, "ENV_FAILURE reset threw");
}

size_t csv_rows(const std::string& dir) { return read_gaits_csv(dir + "/gaits.csv").rows.size(); }

}  // namespace

TEST(GaitsJob, RunsEveryGaitOnceAcrossALostWorkerAndARestart) {
  const auto cfg = parse_config_text(kConfig, "gaits.pbtxt");
  const auto dir = fresh_dir("gaits-job");
  std::set<uint64_t> gaits_seen;
  {
    auto job = make_gaits_job(cfg, dir);
    LeaseTable t(3);
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 12u);
    // The first worker dies holding its gait: the gait goes back to the front and another worker runs it.
    EXPECT_FALSE(run_one(t, "a", true));
    EXPECT_EQ(t.reissued(), 1u);
    for (int i = 0; i < 5; ++i) {
      auto ep = run_one(t, "b");
      ASSERT_TRUE(ep);
      if (i == 0) {
        EXPECT_EQ(ep->spec.attempt(), 2u);
      }
      job->on_episode(std::move(*ep));
    }
    EXPECT_FALSE(job->done());
    EXPECT_NE(job->status(1).find("gaits 5/12"), std::string::npos) << job->status(1);
    EXPECT_EQ(csv_rows(dir), 5u);  // flushed per row, before the job ends
  }                                // the learner stops without on_shutdown (a crash)
  {
    auto job = make_gaits_job(cfg, dir);
    LeaseTable t(3);
    t.start_ids_after(100);  // the daemon continues the capture's numbering
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 7u);  // only what gaits.csv lacks
    EXPECT_NE(job->status(0).find("(5 resumed)"), std::string::npos) << job->status(0);
    while (auto ep = run_one(t, "c")) job->on_episode(std::move(*ep));
    EXPECT_TRUE(job->done());
    job->on_shutdown();
  }
  const auto csv = read_gaits_csv(dir + "/gaits.csv");
  ASSERT_EQ(csv.rows.size(), 12u);
  for (const auto& r : csv.rows) gaits_seen.insert(r.gait.index);
  EXPECT_EQ(gaits_seen.size(), 12u);
  // ct = 10 (A3 - A2), eta = ct: the front is the single gait with the largest tail and smallest trunk.
  const auto front = read_gaits_csv(dir + "/pareto.csv");
  ASSERT_EQ(front.rows.size(), 2u);  // the two omegas tie
  for (const auto& r : front.rows) {
    EXPECT_DOUBLE_EQ(r.gait.amplitude[1], 0.01);
    EXPECT_DOUBLE_EQ(r.gait.amplitude[2], 0.03);
    EXPECT_NEAR(r.st, r.gait.omega / (2 * 3.141592653589793), 1e-12);  // no "st" metric: omega / 2 pi
  }
  // Resuming a finished search is done at once.
  auto again = make_gaits_job(cfg, dir);
  EXPECT_TRUE(again->done());
  fs::remove_all(dir);
}

TEST(GaitsJob, AnotherSearchOrEnvIsRefused) {
  const auto cfg = parse_config_text(kConfig, "gaits.pbtxt");
  const auto dir = fresh_dir("gaits-job-other");
  {
    auto job = make_gaits_job(cfg, dir);
    LeaseTable t(3);
    job->poll(t, 0);
    // Gaits 0-2: the third has a tail amplitude of 0.02, which the changed grid below does not have.
    for (int i = 0; i < 3; ++i) job->on_episode(std::move(*run_one(t, "a")));
  }
  std::string other = kConfig;
  other.replace(other.find("max: 0.03"), 9, "max: 0.025");
  EXPECT_THROW(make_gaits_job(parse_config_text(other, "other.pbtxt"), dir), GaitsCsvError);
  // The same search in another env: the earlier run's config.pbtxt (the daemon writes it) says so.
  std::ofstream(dir + "/config.pbtxt") << config_to_text(cfg);
  EXPECT_NO_THROW(make_gaits_job(cfg, dir));
  std::string env = kConfig;
  env.replace(env.find("resolution: 16"), 14, "resolution: 24");
  try {
    make_gaits_job(parse_config_text(env, "env.pbtxt"), dir);
    FAIL() << "another env accepted";
  } catch (const GaitsCsvError& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(GaitsJob, AGaitThatFailsEveryAttemptIsRecordedAsFailedAndTheSearchEnds) {
  const auto cfg = parse_config_text(kConfig, "gaits.pbtxt");
  const auto dir = fresh_dir("gaits-job-abandoned");
  uint64_t lost_episode = 0;
  {
    auto job = make_gaits_job(cfg, dir);
    LeaseTable t(3);
    job->poll(t, 0);
    // A failed attempt goes back to the front, so the first gait fails all three times.
    for (int k = 0; k < 3; ++k) fail_one(t, "a");
    auto gone = t.take_abandoned();
    ASSERT_EQ(gone.size(), 1u);
    lost_episode = gone[0].spec.episode_id();
    job->on_abandoned(gone[0].spec, gone[0].reason());
    while (auto ep = run_one(t, "b")) job->on_episode(std::move(*ep));
    EXPECT_TRUE(job->done());
    EXPECT_NE(job->status(1).find("gaits 12/12"), std::string::npos) << job->status(1);
    EXPECT_NE(job->status(1).find("abandoned 1"), std::string::npos) << job->status(1);
    job->on_shutdown();
  }
  const auto csv = read_gaits_csv(dir + "/gaits.csv");
  ASSERT_EQ(csv.rows.size(), 12u);
  const auto row = std::find_if(csv.rows.begin(), csv.rows.end(),
                                [&](const GaitResult& r) { return r.episode_id == lost_episode; });
  ASSERT_NE(row, csv.rows.end());
  EXPECT_EQ(row->gait.index, 0u);
  EXPECT_EQ(row->early_stop, "abandoned: worker error: ENV_FAILURE reset threw");
  EXPECT_TRUE(std::isnan(row->ct) && std::isnan(row->eta));
  EXPECT_EQ(row->steps, 0u);
  // In no ranking, so BC never asks the capture for frames it does not have.
  const auto best = best_gait_results(dir + "/gaits.csv", GaitRank::kReturn, 12);
  EXPECT_EQ(best.size(), 11u);
  EXPECT_EQ(std::count_if(best.begin(), best.end(),
                          [&](const GaitResult& r) { return r.episode_id == lost_episode; }),
            0);
  // A resumed search does not run it again, and still shows it.
  auto again = make_gaits_job(cfg, dir);
  EXPECT_TRUE(again->done());
  EXPECT_NE(again->status(0).find("abandoned 1"), std::string::npos) << again->status(0);
  fs::remove_all(dir);
}

TEST(GaitsJob, ASearchWithSkippedRepeatsFinishesAndResumesOnItsIndices) {
  // A2 in {0, 0.01} x p2 in {0, pi}: on A2 = 0 the two phases are one gait, so of the 24 grid points the 6
  // odd indices below 12 are skipped and the search runs 18 gaits keyed by their grid index.
  std::string text = kConfig;
  text.replace(text.find("amplitude { min: 0.01 max: 0.02 points: 2 }"), 44,
               "amplitude { min: 0 max: 0.01 points: 2 }");
  text.replace(text.find("omega { min: 6 max: 12 points: 2 }"), 35,
               "omega { min: 6 max: 12 points: 2 } phase { min: 0 max: 0 } "
               "phase { min: 0 max: 3.141592653589793 points: 2 } phase { min: 0 max: 0 } "
               "phase { min: 0 max: 0 }");
  const auto cfg = parse_config_text(text, "gaps.pbtxt");
  const auto dir = fresh_dir("gaits-job-gaps");
  {
    auto job = make_gaits_job(cfg, dir);
    LeaseTable t(3);
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 18u);
    for (int i = 0; i < 7; ++i) job->on_episode(std::move(*run_one(t, "a")));
    EXPECT_NE(job->status(1).find("gaits 7/18"), std::string::npos) << job->status(1);
  }  // a crash
  {
    auto job = make_gaits_job(cfg, dir);
    LeaseTable t(3);
    t.start_ids_after(100);
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 11u);
    EXPECT_NE(job->status(0).find("(7 resumed)"), std::string::npos) << job->status(0);
    while (auto ep = run_one(t, "b")) job->on_episode(std::move(*ep));
    EXPECT_TRUE(job->done());
    // ct = 10 (A3 - A2) is largest for A2 = 0, A3 = 0.03: grid index 8 (position 4 in the list).
    EXPECT_NE(job->status(1).find("gaits 18/18"), std::string::npos) << job->status(1);
    EXPECT_NE(job->status(1).find("best C_T 0.3 (gait 8)"), std::string::npos) << job->status(1);
    job->on_shutdown();
  }
  const auto csv = read_gaits_csv(dir + "/gaits.csv");
  ASSERT_EQ(csv.rows.size(), 18u);
  std::set<uint64_t> idx;
  for (const auto& r : csv.rows) {
    idx.insert(r.gait.index);
    EXPECT_FALSE(r.gait.index < 12 && r.gait.index % 2 == 1) << r.gait.index;  // a skipped repeat
    if (r.gait.amplitude[1] == 0) {
      EXPECT_EQ(r.gait.phase[1], 0.0);
    }
  }
  EXPECT_EQ(idx.size(), 18u);
  EXPECT_EQ(*idx.rbegin(), 23u);
  const auto front = read_gaits_csv(dir + "/pareto.csv");
  ASSERT_EQ(front.rows.size(), 2u);  // A2 0, A3 0.03 at both omegas
  for (const auto& r : front.rows) EXPECT_TRUE(r.gait.index == 8 || r.gait.index == 10) << r.gait.index;
  EXPECT_EQ(best_gait_results(dir + "/gaits.csv", GaitRank::kCt, 30).size(), 18u);
  EXPECT_TRUE(make_gaits_job(cfg, dir)->done());
  fs::remove_all(dir);
}

namespace {

// 8 Sobol gaits over the trunk and tail amplitudes and omega, then the optimiser: 10 episodes in
// generations of 4, 4 and 2.
const char* kOptimiserConfig = R"(
env { fish { resolution: 16 } max_steps: 10 }
job {
  mode: GAITS
  gait_search {
    method: SOBOL
    samples: 8
    amplitude { min: 0 max: 0 }
    amplitude { min: 0.01 max: 0.02 }
    amplitude { min: 0.01 max: 0.03 }
    amplitude { min: 0 max: 0 }
    omega { min: 6 max: 12 }
    optimiser { budget: 10 lambda: 4 }
  }
}
)";

size_t rows_of_stage(const GaitsCsv& csv, const std::string& stage) {
  return size_t(std::count_if(csv.rows.begin(), csv.rows.end(), [&](auto& r) { return r.stage == stage; }));
}

}  // namespace

TEST(GaitsJob, TheOptimiserRunsAfterTheSampleInParallelGenerationsAndResumesMidGeneration) {
  const auto cfg = parse_config_text(kOptimiserConfig, "opt.pbtxt");
  // Uninterrupted, each batch of leases finishing last first.
  const auto whole = fresh_dir("gaits-job-opt-whole");
  {
    auto job = make_gaits_job(cfg, whole);
    LeaseTable t(3);
    std::vector<size_t> batches;
    while (!job->done()) {
      job->poll(t, 0);
      batches.push_back(run_all_backwards(*job, t));
    }
    // The sample, then each generation's candidates at once: as many workers busy as lambda.
    EXPECT_EQ(batches, (std::vector<size_t>{8, 4, 4, 2}));
    EXPECT_NE(job->status(1).find("gaits 18/18"), std::string::npos) << job->status(1);
    EXPECT_NE(job->status(1).find("optimiser done best return"), std::string::npos) << job->status(1);
    job->on_shutdown();
  }
  // Killed in the optimiser's first generation with 2 of its 4 results in, then resumed.
  const auto dir = fresh_dir("gaits-job-opt");
  {
    auto job = make_gaits_job(cfg, dir);
    LeaseTable t(3);
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 8u);  // no optimiser before the sample is in
    for (int i = 0; i < 8; ++i) job->on_episode(std::move(*run_one(t, "a")));
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 4u);
    EXPECT_NE(job->status(1).find("gaits 8/18"), std::string::npos) << job->status(1);
    EXPECT_NE(job->status(1).find("optimiser cmaes 1"), std::string::npos) << job->status(1);
    for (int i = 0; i < 2; ++i) job->on_episode(std::move(*run_one(t, "a")));
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 2u);  // the generation's other two: the next one waits for them
  }
  {
    auto job = make_gaits_job(cfg, dir);
    LeaseTable t(3);
    t.start_ids_after(100);
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 2u);  // the rest of generation 1 only
    EXPECT_NE(job->status(0).find("(10 resumed)"), std::string::npos) << job->status(0);
    while (!job->done()) {
      job->poll(t, 0);
      while (auto ep = run_one(t, "b")) job->on_episode(std::move(*ep));
    }
    job->on_shutdown();
  }
  const auto a = read_gaits_csv(whole + "/gaits.csv"), b = read_gaits_csv(dir + "/gaits.csv");
  ASSERT_EQ(b.rows.size(), 18u);
  EXPECT_EQ(rows_of_stage(b, "sobol"), 8u);
  EXPECT_EQ(rows_of_stage(b, "cmaes 1"), 4u);
  EXPECT_EQ(rows_of_stage(b, "cmaes 2"), 4u);
  EXPECT_EQ(rows_of_stage(b, "cmaes 3"), 2u);
  // Every gait once, keyed after the sample's; the same gaits as the uninterrupted run in another order.
  std::map<uint64_t, const GaitResult*> by_index;
  for (const auto& r : a.rows) by_index[r.gait.index] = &r;
  std::set<uint64_t> seen;
  for (const auto& r : b.rows) {
    EXPECT_TRUE(seen.insert(r.gait.index).second) << r.gait.index;
    ASSERT_TRUE(by_index.count(r.gait.index)) << r.gait.index;
    EXPECT_TRUE(r.gait.same_parameters(by_index[r.gait.index]->gait)) << r.gait.index;
    EXPECT_EQ(r.stage, by_index[r.gait.index]->stage);
    EXPECT_EQ(r.stage == "sobol", r.gait.index < 8) << r.gait.index;
  }
  EXPECT_EQ(*seen.rbegin(), 17u);
  // BC's ranking keeps to the sample; the equal-budget one takes the optimiser's gaits too.
  for (const auto& r : best_gait_results(b, GaitRank::kReturn, 18)) EXPECT_EQ(r.stage, "sobol");
  EXPECT_EQ(best_gait_results(b, GaitRank::kReturn, 18, GaitStages::kAll).size(), 18u);
  EXPECT_TRUE(make_gaits_job(cfg, dir)->done());
  // Its rows under a config that has no optimiser, or a first stage that is not finished: refused.
  std::string off = kOptimiserConfig;
  off.replace(off.find("budget: 10"), 10, "budget: 0");
  EXPECT_THROW(make_gaits_job(parse_config_text(off, "off.pbtxt"), dir), GaitsCsvError);
  std::string more = kOptimiserConfig;
  more.replace(more.find("samples: 8"), 10, "samples: 16");
  EXPECT_THROW(make_gaits_job(parse_config_text(more, "more.pbtxt"), dir), GaitsCsvError);
  // A larger budget continues where it ended.
  std::string larger = kOptimiserConfig;
  larger.replace(larger.find("budget: 10"), 10, "budget: 12");
  {
    auto job = make_gaits_job(parse_config_text(larger, "larger.pbtxt"), dir);
    LeaseTable t(3);
    t.start_ids_after(200);
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 2u);  // generation 3's last two slots
    while (auto ep = run_one(t, "c")) job->on_episode(std::move(*ep));
    EXPECT_TRUE(job->done());
  }
  fs::remove_all(whole);
  fs::remove_all(dir);
}

TEST(GaitsJob, AGaitsCsvFromBeforeTheStageColumnContinues) {
  const auto cfg = parse_config_text(kConfig, "gaits.pbtxt");
  const auto dir = fresh_dir("gaits-job-v1");
  fs::create_directories(dir);
  {
    // Three rows as a build before the column wrote them: 19 fields.
    const GaitList list = gait_list(cfg.job().gait_search());
    std::ofstream out(dir + "/gaits.csv");
    out << kGaitsCsvHeaderV1 << '\n';
    for (size_t i = 0; i < 3; ++i) {
      GaitResult r;
      r.gait = list.gaits[i];
      r.ret = -1, r.steps = 10, r.episode_id = i + 1;
      std::string row = gaits_csv_row(r);
      row.pop_back();  // the empty stage's comma
      out << row << '\n';
    }
  }
  ASSERT_EQ(read_gaits_csv(dir + "/gaits.csv").rows.size(), 3u);
  EXPECT_TRUE(read_gaits_csv(dir + "/gaits.csv").v1);
  auto job = make_gaits_job(cfg, dir);
  LeaseTable t(3);
  job->poll(t, 0);
  EXPECT_EQ(t.queued(), 9u);
  while (auto ep = run_one(t, "a")) job->on_episode(std::move(*ep));
  EXPECT_TRUE(job->done());
  const auto csv = read_gaits_csv(dir + "/gaits.csv");
  EXPECT_FALSE(csv.v1);
  ASSERT_EQ(csv.rows.size(), 12u);
  EXPECT_EQ(rows_of_stage(csv, "grid"), 12u);
  EXPECT_EQ(csv.rows[0].episode_id, 1u);
  fs::remove_all(dir);
}
