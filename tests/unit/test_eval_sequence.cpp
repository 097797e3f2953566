// EvalSequenceJob (learner/eval_sequence.h) driven through a LeaseTable without sockets: trig-gait
// evaluations (no weights) run at once and spread over the workers, a checkpoint's (weights) runs alone, and
// every result is handed over in list order whichever episode ends first.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "eval_sequence.h"

using namespace fishrl;

namespace {

// One episode, taken only by its own id; on_shutdown logs the name (the pipeline's result callback).
class FakeEval final : public Job {
 public:
  FakeEval(std::string name, bool weights, std::vector<std::string>& log)
      : name_(std::move(name)), weights_(weights), log_(log) {
    w_.set_version(7);
  }
  std::string name() const override { return name_; }
  void poll(LeaseTable& t, double) override {
    if (id_) return;
    wire::EpisodeSpec s;
    s.set_tag(name_);
    id_ = t.add_episode(s);
  }
  void on_episode(CompletedEpisode&& ep) override {
    EXPECT_EQ(ep.spec.episode_id(), id_) << name_ << " was handed another evaluation's episode";
    got_ = got_ || ep.spec.episode_id() == id_;
  }
  void on_abandoned(const wire::EpisodeSpec& spec, const std::string&) override {
    EXPECT_EQ(spec.episode_id(), id_) << name_ << " was told of another evaluation's abandoned episode";
    got_ = got_ || spec.episode_id() == id_;
  }
  bool done() const override { return got_; }
  const wire::Weights* weights(uint64_t v) const override { return weights_ && v == 7 ? &w_ : nullptr; }
  uint64_t latest_weights_version() const override { return weights_ ? 7 : 0; }
  std::string status(double) const override { return name_; }
  void on_shutdown() override { log_.push_back(name_); }

 private:
  std::string name_;
  bool weights_;
  std::vector<std::string>& log_;
  wire::Weights w_;
  uint64_t id_ = 0;
  bool got_ = false;
};

EvalSequenceJob::Eval eval(const std::string& name, bool weights, std::vector<std::string>& log) {
  return {[name, weights, &log] { return std::make_unique<FakeEval>(name, weights, log); }, weights};
}

// Runs `lease` to a one-frame summary and hands the episode to the job.
void finish(LeaseTable& t, Job& job, const std::string& worker, const wire::Lease& lease) {
  wire::FrameChunk c;
  c.set_lease_id(lease.lease_id());
  c.set_episode_id(lease.spec().episode_id());
  c.set_attempt(lease.spec().attempt());
  auto* f = c.add_frames();
  f->add_obs(0.f);
  f->add_action(0.f);
  f->add_raw_action(0.f);
  f->set_terminated(true);
  ASSERT_EQ(t.on_chunk(worker, c), ChunkVerdict::kAccepted);
  wire::EpisodeSummary s;
  s.set_lease_id(lease.lease_id());
  s.set_episode_id(lease.spec().episode_id());
  s.set_attempt(lease.spec().attempt());
  s.set_chunks(1);
  s.set_steps(1);
  std::optional<CompletedEpisode> done;
  ASSERT_EQ(t.on_summary(worker, s, &done), ChunkVerdict::kAccepted);
  ASSERT_TRUE(done);
  job.on_episode(std::move(*done));
}

}  // namespace

TEST(EvalSequence, GaitsRunAtOnceACheckpointAloneAndResultsComeInListOrder) {
  std::vector<std::string> log;
  EvalSequenceJob seq({eval("gait a", false, log), eval("gait b", false, log), eval("gait c", false, log),
                       eval("checkpoint", true, log), eval("gait d", false, log)});
  LeaseTable t(3);
  seq.poll(t, 0);
  EXPECT_EQ(seq.running(), 3u);  // the three gaits, not the checkpoint behind them
  EXPECT_EQ(t.queued(), 3u);
  EXPECT_EQ(seq.latest_weights_version(), 0u);
  auto a = t.issue("w1", 0, 100), b = t.issue("w2", 0, 100), c = t.issue("w3", 0, 100);
  ASSERT_TRUE(a && b && c);
  // b and c end before a: nothing is handed over until a is, then all three in list order.
  finish(t, seq, "w3", *c);
  finish(t, seq, "w2", *b);
  seq.poll(t, 0);
  EXPECT_TRUE(log.empty());
  EXPECT_EQ(t.queued(), 0u) << "the checkpoint started beside gaits";
  finish(t, seq, "w1", *a);
  seq.poll(t, 0);
  EXPECT_EQ(log, (std::vector<std::string>{"gait a", "gait b", "gait c"}));
  // The checkpoint runs alone: the gait behind it waits, and its weights are the sequence's.
  EXPECT_EQ(seq.running(), 1u);
  EXPECT_EQ(t.queued(), 1u);
  EXPECT_EQ(seq.latest_weights_version(), 7u);
  EXPECT_NE(seq.weights(7), nullptr);
  auto k = t.issue("w1", 0, 100);
  ASSERT_TRUE(k);
  finish(t, seq, "w1", *k);
  seq.poll(t, 0);
  EXPECT_EQ(log.back(), "checkpoint");
  EXPECT_EQ(seq.latest_weights_version(), 0u);
  EXPECT_EQ(seq.running(), 1u);  // gait d
  EXPECT_FALSE(seq.done());
  auto d = t.issue("w2", 0, 100);
  ASSERT_TRUE(d);
  finish(t, seq, "w2", *d);
  EXPECT_TRUE(seq.done());
  seq.on_shutdown();  // the pipeline shuts a finished stage down
  EXPECT_EQ(log, (std::vector<std::string>{"gait a", "gait b", "gait c", "checkpoint", "gait d"}));
}

TEST(EvalSequence, ACheckpointFirstHoldsBackTheGaitsAfterIt) {
  std::vector<std::string> log;
  EvalSequenceJob seq({eval("checkpoint", true, log), eval("gait", false, log)});
  LeaseTable t(3);
  seq.poll(t, 0);
  EXPECT_EQ(seq.running(), 1u);
  EXPECT_EQ(t.queued(), 1u);
  auto k = t.issue("w1", 0, 100);
  ASSERT_TRUE(k);
  EXPECT_EQ(k->spec().tag(), "checkpoint");
  finish(t, seq, "w1", *k);
  seq.poll(t, 0);
  EXPECT_EQ(log, (std::vector<std::string>{"checkpoint"}));
  EXPECT_EQ(t.queued(), 1u);
}

// Each episode reaches only the evaluation that queued it (FakeEval fails the test otherwise): an abandoned
// one too, and one the sequence did not queue reaches none.
TEST(EvalSequence, AnEpisodeReachesOnlyTheEvaluationThatQueuedIt) {
  std::vector<std::string> log;
  EvalSequenceJob seq({eval("gait a", false, log), eval("gait b", false, log)});
  LeaseTable t(1);
  seq.poll(t, 0);
  wire::EpisodeSpec other;
  other.set_tag("another job's");
  t.add_episode(other);
  auto a = t.issue("w1", 0, 100), b = t.issue("w2", 0, 100), x = t.issue("w3", 0, 100);
  ASSERT_TRUE(a && b && x);
  EXPECT_EQ(x->spec().tag(), "another job's");
  finish(t, seq, "w3", *x);
  EXPECT_FALSE(seq.done());
  ASSERT_TRUE(t.confirm("w1", a->lease_id()));  // a started attempt counts toward the cap of 1
  t.worker_lost("w1", "test");
  const auto gone = t.take_abandoned();
  ASSERT_EQ(gone.size(), 1u);
  seq.on_abandoned(gone[0].spec, gone[0].reason());
  finish(t, seq, "w2", *b);
  seq.poll(t, 0);
  EXPECT_TRUE(seq.done());
  seq.on_shutdown();
  EXPECT_EQ(log, (std::vector<std::string>{"gait a", "gait b"}));
}
