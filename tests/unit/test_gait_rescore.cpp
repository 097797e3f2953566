// A finished gait search ranked for another reward preference (learner/gait_rescore.h): the return under
// (alpha', beta') from the return and the thrust and work terms' sums, a search dir's rows re-scored from its
// capture, and the refusals that name what to do (no capture, a gait missing from it, a term recorded with
// weight 0). That the re-weighed terms give the reward a run with the new preference computes is checked on
// the fish itself: tests/physics/test_fish_env.cpp, FishEnv.APreferenceChangesOnlyTheThrustAndWorkTerms.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "capture.h"
#include "config_load.h"
#include "gait_rescore.h"

using namespace fishrl;
namespace fs = std::filesystem;

namespace {

std::string fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

EnvConfig env_with(double alpha, double beta) {
  EnvConfig e;
  e.mutable_fish()->set_resolution(16);
  e.mutable_fish()->set_alpha(alpha);
  e.mutable_fish()->set_beta(beta);
  e.set_max_steps(4);
  return e;
}

// One episode of `steps` frames whose every step earns thrust term `thrust` and work term `work` (posture and
// the rest: -1), with the return the worker would send.
void write_episode(CaptureWriter& w, const EnvConfig& env, uint64_t id, int steps, float thrust, float work) {
  capture::Record spec;
  spec.mutable_spec()->set_episode_id(id);
  *spec.mutable_spec()->mutable_env() = env;
  w.append(spec);
  capture::Record chunk;
  auto* c = chunk.mutable_chunk();
  c->set_episode_id(id);
  c->set_attempt(1);
  double ret = 0;
  for (int s = 0; s < steps; ++s) {
    auto* f = c->add_frames();
    f->set_step(s);
    (*f->mutable_reward_terms())["thrust"] = thrust;
    (*f->mutable_reward_terms())["work"] = work;
    (*f->mutable_reward_terms())["posture"] = -1;
    f->set_reward(thrust + work - 1);
    ret += double(thrust) + double(work) - 1;
  }
  w.append(chunk);
  capture::Record sum;
  sum.mutable_summary()->set_episode_id(id);
  sum.mutable_summary()->set_attempt(1);
  sum.mutable_summary()->set_chunks(1);
  sum.mutable_summary()->set_steps(steps);
  sum.mutable_summary()->set_episode_return(ret);
  w.append(sum);
}

// A search at alpha 1, beta 0.1 of three gaits: a strong one (thrust 10, work -4 a step), a thrifty one (6,
// -1) and one that stopped early. By return at beta 0.1 the strong one leads (4 x 5 = 20 against 4 x 4 = 16);
// at beta 0.5, where work weighs five times as much, the thrifty one does (4 x 0 = 0 against 4 x (-15) =
// -60).
std::string write_search(const std::string& name) {
  const std::string dir = fresh_dir(name);
  RunConfig cfg;
  *cfg.mutable_env() = env_with(1, 0.1);
  std::ofstream(dir + "/config.pbtxt") << config_to_text(cfg);
  {
    CaptureWriter w(dir + "/capture.fishrec");
    write_episode(w, cfg.env(), 1, 4, 10, -4);
    write_episode(w, cfg.env(), 2, 4, 6, -1);
    write_episode(w, cfg.env(), 3, 2, 1, -1);
  }
  std::ofstream csv(dir + "/gaits.csv");
  csv << kGaitsCsvHeaderV1 << "\n";  // rows as written before the stage column
  csv << "0,0,0.02,0.03,0,12,0,0,0,0,0.9,0,6,0.15,2,20,4,,1\n";
  csv << "1,0,0.01,0.01,0,6,0,0,0,0,0.4,0,1,0.4,1,16,4,,2\n";
  csv << "2,0,0.03,0.03,0,18,0,0,0,0,0,0,0,0,0,-1,2,links folding,3\n";
  return dir;
}

}  // namespace

TEST(GaitRescore, ReturnUnderAnotherPreferenceReweighsOnlyThrustAndWork) {
  const RewardTermSums s{40, -16};  // return 20 = 40 - 16 - 4 (posture)
  EXPECT_DOUBLE_EQ(rescored_return(20, s, {1, 0.1}, {1, 0.1}), 20);
  EXPECT_DOUBLE_EQ(rescored_return(20, s, {1, 0.1}, {1, 0.5}), 40 - 80 - 4);
  EXPECT_DOUBLE_EQ(rescored_return(20, s, {1, 0.1}, {2, 0}), 80 - 0 - 4);
  EXPECT_DOUBLE_EQ(rescored_return(20, s, {2, 0.1}, {1, 0.1}),
                   20 - 20);  // thrust recorded at alpha 2, halved
}

TEST(GaitRescore, ATermRecordedWithWeightZeroCannotBeReweighed) {
  try {
    rescored_return(5, {0, -3}, {1, 0}, {1, 0.1});
    FAIL() << "beta 0 -> 0.1 was re-scored";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("beta 0"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(rescored_return(5, {0, -3}, {1, 0}, {0.5, 0}), 5);  // alpha 1 -> 0.5 of a zero thrust sum
}

TEST(GaitRescore, OnlyAlphaAndBetaMayDiffer) {
  EXPECT_TRUE(same_env_but_preference(env_with(1, 0.1), env_with(1, 0.1)));
  EXPECT_TRUE(same_env_but_preference(env_with(1, 0.1), env_with(2, 0.5)));
  EnvConfig finer = env_with(1, 0.5);
  finer.mutable_fish()->set_resolution(32);
  EXPECT_FALSE(same_env_but_preference(env_with(1, 0.1), finer));
}

TEST(GaitRescore, ASearchOfAnotherBetaIsRankedByItsReScoredReturns) {
  const std::string dir = write_search("rescore-beta");
  const SearchForPreference same = read_search_for(dir, env_with(1, 0.1));
  EXPECT_FALSE(same.rescored);
  EXPECT_EQ(same.csv.rows[0].ret, 20);
  EXPECT_EQ(best_gait_results(same.csv, GaitRank::kReturn, 1).at(0).gait.index, 0u);

  const SearchForPreference s = read_search_for(dir, env_with(1, 0.5));
  ASSERT_TRUE(s.rescored) << s.note;
  EXPECT_EQ(s.search, (Preference{1, 0.1}));
  EXPECT_EQ(s.now, (Preference{1, 0.5}));
  ASSERT_EQ(s.csv.rows.size(), 3u);
  EXPECT_NEAR(s.csv.rows[0].ret, 4 * (10 - 20 - 1), 1e-9);
  EXPECT_NEAR(s.csv.rows[1].ret, 4 * (6 - 5 - 1), 1e-9);
  EXPECT_NEAR(s.csv.rows[2].ret, 2 * (1 - 5 - 1), 1e-9);  // stopped early: re-scored, but in no ranking
  const auto best = best_gait_results(s.csv, GaitRank::kReturn, 3);
  ASSERT_EQ(best.size(), 2u);
  EXPECT_EQ(best[0].gait.index, 1u);
  EXPECT_EQ(best[1].gait.index, 0u);
  EXPECT_EQ(s.csv.rows[0].ct, 0.9);  // the physics is the search's
  EXPECT_NE(s.note.find("re-scored for alpha 1 beta 0.5"), std::string::npos) << s.note;
}

TEST(GaitRescore, FramesReweighedSumToTheReScoredReturn) {
  const std::string dir = write_search("rescore-frames");
  std::vector<CapturedEpisode> eps;
  read_captured_episodes(dir + "/capture.fishrec", [&](CapturedEpisode&& e) { eps.push_back(std::move(e)); });
  ASSERT_EQ(eps.size(), 3u);
  CapturedEpisode e = eps[0];
  rescore_frames(e, {1, 0.1}, {1, 0.5});
  EXPECT_NEAR(e.frame_return(), 4 * (10 - 20 - 1), 1e-4);
  EXPECT_NEAR(e.summary.episode_return(), 4 * (10 - 20 - 1), 1e-9);
  EXPECT_EQ(e.chunks[0].frames(0).reward_terms().at("work"), -20.f);
  EXPECT_EQ(e.chunks[0].frames(0).reward_terms().at("thrust"), 10.f);
  EXPECT_EQ(e.chunks[0].frames(0).reward_terms().at("posture"), -1.f);
}

TEST(GaitRescore, AnImpossibleReScoringIsRefusedWithTheRemedy) {
  const std::string dir = write_search("rescore-refused");
  fs::rename(dir + "/capture.fishrec", dir + "/capture.aside");
  EXPECT_FALSE(read_search_for(dir, env_with(1, 0.1)).rescored);  // the same preference needs no capture
  try {
    read_search_for(dir, env_with(1, 0.5));
    FAIL() << "re-scored without a capture";
  } catch (const GaitsCsvError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("capture.fishrec does not exist"), std::string::npos) << m;
    EXPECT_NE(m.find("drop job.bc_gait_run"), std::string::npos) << m;
  }
  // A capture that lacks a gait which ran to the time limit: that gait's return would be the old one.
  {
    CaptureWriter w(dir + "/capture.fishrec");
    write_episode(w, env_with(1, 0.1), 1, 4, 10, -4);
  }
  try {
    read_search_for(dir, env_with(1, 0.5));
    FAIL() << "re-scored with a gait missing from the capture";
  } catch (const GaitsCsvError& e) {
    EXPECT_NE(std::string(e.what()).find("1 of its 3 gaits that ran to the time limit are not in"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("first: gait 1, episode 2"), std::string::npos) << e.what();
  }
  // A search whose env differs in more than the preference: its episodes are not this env's; not re-scored.
  EnvConfig finer = env_with(1, 0.5);
  finer.mutable_fish()->set_resolution(32);
  const SearchForPreference other = read_search_for(dir, finer);
  EXPECT_FALSE(other.rescored);
  EXPECT_EQ(other.csv.rows[0].ret, 20);
  EXPECT_NE(other.note.find("another env"), std::string::npos) << other.note;
}

TEST(GaitRescore, ASearchRecordedAtBetaZeroCannotBeRankedForABeta) {
  const std::string dir = fresh_dir("rescore-beta0");
  RunConfig cfg;
  *cfg.mutable_env() = env_with(1, 0);
  std::ofstream(dir + "/config.pbtxt") << config_to_text(cfg);
  {
    CaptureWriter w(dir + "/capture.fishrec");
    write_episode(w, cfg.env(), 1, 4, 10, 0);
  }
  std::ofstream(dir + "/gaits.csv") << kGaitsCsvHeaderV1
                                    << "\n0,0,0.02,0.03,0,12,0,0,0,0,0.9,0,6,0.15,2,36,4,,1\n";
  try {
    read_search_for(dir, env_with(1, 0.1));
    FAIL() << "a beta-0 search was re-scored for beta 0.1";
  } catch (const GaitsCsvError& e) {
    EXPECT_NE(std::string(e.what()).find("the search ran with beta 0"), std::string::npos) << e.what();
  }
}
