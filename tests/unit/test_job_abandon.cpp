// Jobs driven through a LeaseTable without sockets: PPO runs another episode in the place of one that was
// abandoned and fails only when they all are; an evaluation ends and says it failed; PPO's update cadence
// (rounds of frames, or an update after every N episodes as in the paper).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "checkpoint.h"
#include "config_load.h"
#include "eval_job.h"
#include "ppo_job.h"

using namespace fishrl;
namespace fs = std::filesystem;

namespace {

const char* kConfig = R"(
env { pendulum {} max_steps: 200 }
job { mode: PPO total_steps: 100000 }
learner { threads: 1 }
ppo { num_steps: 400 }
)";

std::string fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  return d.string();
}

// Fails the next queued episode on every attempt (the worker's env throws) and tells the job; returns the
// episode's seed.
uint64_t abandon_next(LeaseTable& t, Job& job, uint32_t attempts) {
  uint64_t seed = 0;
  for (uint32_t k = 0; k < attempts; ++k) {
    auto l = t.issue("w", 0, 100);
    EXPECT_TRUE(l);
    if (!l) return 0;
    seed = l->spec().seed();
    EXPECT_TRUE(t.confirm("w", l->lease_id()));  // the heartbeat a worker sends as it starts
    t.worker_error("w", "ENV_FAILURE reset threw");
  }
  auto gone = t.take_abandoned();
  EXPECT_EQ(gone.size(), 1u);
  for (auto& a : gone) job.on_abandoned(a.spec, a.reason());
  return seed;
}

// Runs the next queued episode to a one-frame summary (a terminal frame when `terminal`: nothing to
// bootstrap, so PPO can train on it).
std::optional<CompletedEpisode> complete_next(LeaseTable& t, bool terminal = false) {
  auto l = t.issue("w", 0, 100);
  if (!l) return std::nullopt;
  wire::FrameChunk c;
  c.set_lease_id(l->lease_id());
  c.set_episode_id(l->spec().episode_id());
  c.set_attempt(l->spec().attempt());
  auto* f = c.add_frames();
  f->set_weights_version(l->spec().policy().network().weights_version());
  for (int i = 0; i < 3; ++i) f->add_obs(0.f);
  f->add_action(0.f);
  f->add_raw_action(0.f);
  f->set_terminated(terminal);
  EXPECT_EQ(t.on_chunk("w", c), ChunkVerdict::kAccepted);
  wire::EpisodeSummary s;
  s.set_lease_id(l->lease_id());
  s.set_episode_id(l->spec().episode_id());
  s.set_attempt(l->spec().attempt());
  s.set_chunks(1);
  s.set_steps(1);
  std::optional<CompletedEpisode> done;
  EXPECT_EQ(t.on_summary("w", s, &done), ChunkVerdict::kAccepted);
  return done;
}

}  // namespace

TEST(JobAbandon, PpoReplacesAbandonedEpisodesAndFailsOnlyWhenEveryOneIs) {
  const auto cfg = parse_config_text(kConfig, "ppo.pbtxt");
  const uint32_t cap = cfg.learner().max_episode_attempts();
  const auto dir = fresh_dir("job-abandon-ppo");
  auto job = make_ppo_job(cfg, PpoJobOptions{dir, false, ""});
  LeaseTable t(cap);
  job->poll(t, 0);
  ASSERT_EQ(t.queued(), 2u);  // 400 frames of 200-step episodes
  std::set<uint64_t> seeds;
  // Nine abandoned, then one accepted: the round goes on, each lost episode replaced with a fresh seed.
  for (int i = 0; i < 9; ++i) {
    seeds.insert(abandon_next(t, *job, cap));
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 2u) << "the abandoned episode was not replaced";
    EXPECT_EQ(job->failure(), "");
  }
  EXPECT_EQ(seeds.size(), 9u);
  auto ep = complete_next(t);
  ASSERT_TRUE(ep);
  job->on_episode(std::move(*ep));
  job->poll(t, 0);
  // Ten in a row with none accepted between: every episode of this config fails, and the job says so.
  for (int i = 0; i < 9; ++i) {
    abandon_next(t, *job, cap);
    job->poll(t, 0);
    EXPECT_EQ(job->failure(), "") << "after " << i + 1 << " in a row";
  }
  abandon_next(t, *job, cap);
  EXPECT_NE(job->failure().find("10 episodes abandoned in a row"), std::string::npos) << job->failure();
  EXPECT_NE(job->failure().find("worker error: ENV_FAILURE reset threw"), std::string::npos);
  EXPECT_NE(job->status(0).find("abandoned 19"), std::string::npos) << job->status(0);
  fs::remove_all(dir);
}

// An evaluation loads its checkpoint off the event loop and queues its episodes once it has the weights.
static void poll_until_queued(Job& eval, LeaseTable& t) {
  const auto before = t.queued();
  for (int i = 0; i < 1000 && t.queued() == before; ++i) {
    eval.poll(t, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GT(t.queued(), before) << "the evaluation never queued its episodes";
}

TEST(JobAbandon, AnEvaluationWithAnAbandonedEpisodeEndsAndSaysItFailed) {
  const auto cfg = parse_config_text(kConfig, "ppo.pbtxt");
  const uint32_t cap = cfg.learner().max_episode_attempts();
  const auto dir = fresh_dir("job-abandon-eval");
  make_ppo_job(cfg, PpoJobOptions{dir, false, ""})->on_shutdown();  // a checkpoint to evaluate
  const std::string ck = ppo::latest_checkpoint(dir);
  ASSERT_FALSE(ck.empty());
  // Inside the pipeline: the callback hears the failure once every episode is accounted for.
  std::string heard = "(not called)";
  size_t ran = 0;
  auto eval = make_eval_job(cfg, ck, 2, [&](auto& eps, auto& failure) {
    ran = eps.size();
    heard = failure;
  });
  LeaseTable t(cap);
  poll_until_queued(*eval, t);
  abandon_next(t, *eval, cap);
  EXPECT_FALSE(eval->done());  // the other episode may still come
  auto ep = complete_next(t);
  ASSERT_TRUE(ep);
  eval->on_episode(std::move(*ep));
  EXPECT_TRUE(eval->done());
  EXPECT_EQ(eval->failure(), "");  // its caller decides
  EXPECT_NE(eval->status(0).find("abandoned 1"), std::string::npos) << eval->status(0);
  eval->on_shutdown();
  EXPECT_EQ(ran, 1u);
  EXPECT_EQ(heard,
            "evaluation failed: 1 of 2 episodes abandoned (last: worker error: ENV_FAILURE reset threw)");
  // Standalone (--eval): the job fails, so the learner exits 1 after printing the JSON.
  auto alone = make_eval_job(cfg, ck, 1);
  LeaseTable t2(cap);
  poll_until_queued(*alone, t2);
  EXPECT_EQ(alone->failure(), "");
  abandon_next(t2, *alone, cap);
  EXPECT_TRUE(alone->done());
  EXPECT_NE(alone->failure().find("evaluation failed: 1 of 1 episodes abandoned"), std::string::npos);
  testing::internal::CaptureStdout();
  alone->on_shutdown();
  const std::string json = testing::internal::GetCapturedStdout();
  EXPECT_NE(
      json.find("\"abandoned\":[{\"episode_id\":1,\"reason\":\"worker error: ENV_FAILURE reset threw\"}]"),
      std::string::npos)
      << json;
  EXPECT_NE(json.find("\"failed\":\"evaluation failed"), std::string::npos) << json;
  fs::remove_all(dir);
}

// ppo.episodes_per_update: an update after every N accepted episodes, whatever their length; without it a
// round is num_steps frames, and two one-frame episodes are far from the 400 it needs.
TEST(JobCadence, EpisodesPerUpdateTrainsAfterEveryNEpisodes) {
  for (uint32_t per_update : {0u, 2u}) {
    auto cfg = parse_config_text(kConfig, "ppo.pbtxt");
    cfg.mutable_ppo()->set_episodes_per_update(per_update);
    const auto dir = fresh_dir("job-cadence-" + std::to_string(per_update));
    auto job = make_ppo_job(cfg, PpoJobOptions{dir, false, ""});
    LeaseTable t(cfg.learner().max_episode_attempts());
    job->poll(t, 0);
    EXPECT_EQ(t.queued(), 2u);
    for (int i = 0; i < 2; ++i) {
      auto ep = complete_next(t, true);
      ASSERT_TRUE(ep);
      job->on_episode(std::move(*ep));
    }
    job->poll(t, 0);
    const bool training = job->status(0).find("[training]") != std::string::npos;
    EXPECT_EQ(training, per_update == 2) << job->status(0);
    if (per_update == 2) {
      // The update runs on its own thread; the next poll after it publishes the next weights.
      for (int i = 0; i < 600 && job->status(0).find("[training]") != std::string::npos; ++i) {
        usleep(50000);
        job->poll(t, 0);
      }
      EXPECT_NE(job->status(0).find("iter 1 steps 2/"), std::string::npos) << job->status(0);
      EXPECT_EQ(job->latest_weights_version(), 2u);
    } else {
      EXPECT_GT(t.queued(), 0u);  // more episodes to fill the round of frames
    }
    job->on_shutdown();
    fs::remove_all(dir);
  }
}

// In a pipeline an asynchronous PPO stage's last episodes end during the evaluations; an evaluation takes
// only the episodes it queued, or every later checkpoint's result would be its predecessor's.
TEST(JobCadence, AnEvaluationIgnoresEpisodesItDidNotQueue) {
  const auto cfg = parse_config_text(kConfig, "ppo.pbtxt");
  const auto dir = fresh_dir("job-eval-foreign");
  LeaseTable t(cfg.learner().max_episode_attempts());
  auto ppo = make_ppo_job(cfg, PpoJobOptions{dir, false, ""});
  ppo->poll(t, 0);  // PPO's episodes, still queued when the evaluation starts
  ppo->on_shutdown();
  const std::string ck = ppo::latest_checkpoint(dir);
  ASSERT_FALSE(ck.empty());
  size_t ran = 0;
  auto eval = make_eval_job(cfg, ck, 1, [&](auto& eps, auto&) { ran = eps.size(); });
  poll_until_queued(*eval, t);
  auto foreign = complete_next(t);  // the first queued: PPO's
  ASSERT_TRUE(foreign);
  eval->on_episode(std::move(*foreign));
  EXPECT_FALSE(eval->done()) << "took a PPO episode as its result";
  std::optional<CompletedEpisode> own;
  while (auto ep = complete_next(t))
    if (ep->spec.tag() == "eval") own = std::move(ep);
  ASSERT_TRUE(own);
  eval->on_episode(std::move(*own));
  EXPECT_TRUE(eval->done());
  eval->on_shutdown();
  EXPECT_EQ(ran, 1u);
  fs::remove_all(dir);
}
