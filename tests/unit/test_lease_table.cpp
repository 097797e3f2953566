// The lease table: issue, expire, reissue, drop duplicates and stale attempts, complete exactly once;
// abandon an episode after max_attempts failed attempts.
#include <gtest/gtest.h>

#include "config.pb.h"
#include "lease_table.h"

using namespace fishrl;

static wire::FrameChunk chunk(const wire::Lease& l, uint32_t index, uint32_t first_step, int n) {
  wire::FrameChunk c;
  c.set_lease_id(l.lease_id());
  c.set_episode_id(l.spec().episode_id());
  c.set_attempt(l.spec().attempt());
  c.set_chunk_index(index);
  for (int i = 0; i < n; ++i) c.add_frames()->set_step(first_step + i);
  return c;
}

static wire::EpisodeSummary summary(const wire::Lease& l, uint32_t chunks, uint32_t steps) {
  wire::EpisodeSummary s;
  s.set_lease_id(l.lease_id());
  s.set_episode_id(l.spec().episode_id());
  s.set_attempt(l.spec().attempt());
  s.set_chunks(chunks);
  s.set_steps(steps);
  return s;
}

TEST(LeaseTable, IssueChunksComplete) {
  LeaseTable t(3);
  t.add_episode({});
  auto l = t.issue("w1", 0, 10);
  ASSERT_TRUE(l);
  EXPECT_EQ(l->spec().attempt(), 1u);
  EXPECT_FALSE(t.issue("w1", 0, 10));  // one lease per worker
  EXPECT_FALSE(t.issue("w2", 0, 10));  // queue empty
  EXPECT_EQ(t.on_chunk("w1", chunk(*l, 0, 0, 5)), ChunkVerdict::kAccepted);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l, 0, 0, 5)), ChunkVerdict::kDuplicate);
  EXPECT_EQ(t.on_chunk("w2", chunk(*l, 1, 5, 5)), ChunkVerdict::kWrongWorker);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l, 1, 5, 5)), ChunkVerdict::kAccepted);
  std::optional<CompletedEpisode> done;
  EXPECT_EQ(t.on_summary("w1", summary(*l, 2, 10), &done), ChunkVerdict::kAccepted);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->chunks.size(), 2u);
  EXPECT_EQ(t.completed(), 1u);
  // The same summary again completes nothing.
  EXPECT_EQ(t.on_summary("w1", summary(*l, 2, 10), &done), ChunkVerdict::kDuplicate);
  EXPECT_FALSE(done);
  EXPECT_EQ(t.completed(), 1u);
}

TEST(LeaseTable, ExpiredLeaseIsReissuedAndOldAttemptDropped) {
  LeaseTable t(3);
  t.add_episode({});
  auto l1 = t.issue("w1", 0, 10);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l1, 0, 0, 5)), ChunkVerdict::kAccepted);
  EXPECT_TRUE(t.expire(5).empty());
  EXPECT_EQ(t.expire(11).size(), 1u);
  EXPECT_EQ(t.reissued(), 1u);
  auto l2 = t.issue("w2", 11, 10);
  ASSERT_TRUE(l2);
  EXPECT_EQ(l2->spec().episode_id(), l1->spec().episode_id());
  EXPECT_EQ(l2->spec().attempt(), 2u);
  // The slow first worker comes back: its chunks and summary are stale.
  EXPECT_EQ(t.on_chunk("w1", chunk(*l1, 1, 5, 5)), ChunkVerdict::kStaleAttempt);
  std::optional<CompletedEpisode> done;
  EXPECT_NE(t.on_summary("w1", summary(*l1, 2, 10), &done), ChunkVerdict::kAccepted);
  EXPECT_FALSE(done);
  // The new attempt starts from chunk 0 and completes with only its own frames.
  EXPECT_EQ(t.on_chunk("w2", chunk(*l2, 0, 0, 7)), ChunkVerdict::kAccepted);
  EXPECT_EQ(t.on_summary("w2", summary(*l2, 1, 7), &done), ChunkVerdict::kAccepted);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->chunks.size(), 1u);
  EXPECT_EQ(done->chunks[0].frames_size(), 7);
  EXPECT_EQ(done->spec.attempt(), 2u);
}

TEST(LeaseTable, LostWorkerReissuesFirst) {
  LeaseTable t(3);
  t.add_episode({});
  t.add_episode({});
  auto a = t.issue("w1", 0, 100);
  EXPECT_EQ(t.worker_lost("w1", "killed").size(), 1u);
  EXPECT_TRUE(t.worker_lost("w1", "killed").empty());
  auto b = t.issue("w2", 1, 100);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->spec().episode_id(), a->spec().episode_id());  // the reissued one goes first
  EXPECT_NE(b->lease_id(), a->lease_id());
}

TEST(LeaseTable, GapBreaksTheAttempt) {
  LeaseTable t(3);
  t.add_episode({});
  auto l = t.issue("w1", 0, 100);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l, 0, 0, 5)), ChunkVerdict::kAccepted);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l, 2, 10, 5)), ChunkVerdict::kOutOfOrder);
  EXPECT_EQ(t.queued(), 1u);
  EXPECT_EQ(t.in_flight(), 0u);
  // Steps that do not continue are a gap too.
  auto l2 = t.issue("w1", 0, 100);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l2, 0, 3, 5)), ChunkVerdict::kOutOfOrder);
}

TEST(LeaseTable, SummaryMustMatchWhatArrived) {
  LeaseTable t(3);
  t.add_episode({});
  auto l = t.issue("w1", 0, 100);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l, 0, 0, 5)), ChunkVerdict::kAccepted);
  std::optional<CompletedEpisode> done;
  EXPECT_EQ(t.on_summary("w1", summary(*l, 2, 10), &done), ChunkVerdict::kOutOfOrder);
  EXPECT_FALSE(done);
  EXPECT_EQ(t.queued(), 1u);
}

TEST(LeaseTable, AbandonedAfterMaxAttemptsWithItsReasons) {
  LeaseTable t(3);
  wire::EpisodeSpec spec;
  spec.set_seed(42);
  spec.set_tag("gait");
  const uint64_t id = t.add_episode(spec);
  auto a1 = t.issue("w1", 0, 10);
  EXPECT_EQ(t.on_chunk("w1", chunk(*a1, 0, 0, 5)), ChunkVerdict::kAccepted);
  EXPECT_EQ(t.worker_lost("w1", "it restarted"), std::vector<uint64_t>{id});
  auto a2 = t.issue("w2", 1, 10);
  EXPECT_TRUE(t.confirm("w2", a2->lease_id()));  // its heartbeat: started, then it hangs
  EXPECT_FALSE(t.confirm("w1", a2->lease_id()));
  EXPECT_EQ(t.expire(12), std::vector<uint64_t>{id});
  auto a3 = t.issue("w1", 12, 10);
  ASSERT_TRUE(a3);
  EXPECT_EQ(a3->spec().attempt(), 3u);
  EXPECT_EQ(t.on_chunk("w1", chunk(*a3, 0, 0, 5)), ChunkVerdict::kAccepted);
  EXPECT_TRUE(t.take_abandoned().empty());
  // The third failure is the last: nothing is reissued, nothing is left in the table.
  EXPECT_TRUE(t.worker_error("w1", "ENV_FAILURE reset threw").empty());
  EXPECT_EQ(t.abandoned(), 1u);
  EXPECT_EQ(t.reissued(), 2u);
  EXPECT_EQ(t.queued(), 0u);
  EXPECT_EQ(t.in_flight(), 0u);
  EXPECT_FALSE(t.issue("w2", 13, 10));
  auto gone = t.take_abandoned();
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_TRUE(t.take_abandoned().empty());  // handed over once
  const auto& a = gone[0];
  EXPECT_EQ(a.spec.episode_id(), id);
  EXPECT_EQ(a.spec.seed(), 42u);
  EXPECT_EQ(a.spec.attempt(), 3u);
  ASSERT_EQ(a.failures.size(), 3u);
  EXPECT_EQ(a.failures[0].kind, AttemptFailure::kWorkerLost);
  EXPECT_EQ(a.failures[1].kind, AttemptFailure::kLeaseExpired);
  EXPECT_EQ(a.failures[2].kind, AttemptFailure::kWorkerError);
  EXPECT_EQ(a.reason(), "worker error: ENV_FAILURE reset threw");
  const std::string line = describe(a);
  for (const char* want : {"episode 1 abandoned after 3 failed attempts", "gait episode, seed 42",
                           "last: worker error: ENV_FAILURE reset threw", "worker lost: it restarted",
                           "lease expired: no summary within 10 s", "fishrl-episode"})
    EXPECT_NE(line.find(want), std::string::npos) << want << " not in: " << line;
  // Late data of any attempt is unknown now, and completes nothing.
  EXPECT_EQ(t.on_chunk("w1", chunk(*a3, 1, 5, 5)), ChunkVerdict::kUnknownLease);
  EXPECT_EQ(t.on_chunk("w2", chunk(*a2, 0, 0, 5)), ChunkVerdict::kUnknownLease);
  std::optional<CompletedEpisode> done;
  EXPECT_NE(t.on_summary("w1", summary(*a3, 1, 5), &done), ChunkVerdict::kAccepted);
  EXPECT_FALSE(done);
  EXPECT_EQ(t.completed(), 0u);
}

TEST(LeaseTable, BrokenStreamsCountTowardTheCap) {
  LeaseTable t(2);
  t.add_episode({});
  t.add_episode({});
  auto l1 = t.issue("w1", 0, 100);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l1, 1, 5, 5)), ChunkVerdict::kOutOfOrder);
  auto l2 = t.issue("w1", 0, 100);
  ASSERT_EQ(l2->spec().episode_id(), l1->spec().episode_id());
  EXPECT_EQ(t.on_chunk("w1", chunk(*l2, 0, 0, 5)), ChunkVerdict::kAccepted);
  std::optional<CompletedEpisode> done;
  EXPECT_EQ(t.on_summary("w1", summary(*l2, 2, 10), &done), ChunkVerdict::kOutOfOrder);
  auto gone = t.take_abandoned();
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0].failures[0].kind, AttemptFailure::kBrokenStream);
  EXPECT_EQ(gone[0].reason(),
            "broken chunk stream: the summary says 2 chunks, 10 steps; 1 chunks, 5 steps arrived");
  // The other episode is untouched and next.
  auto other = t.issue("w1", 0, 100);
  ASSERT_TRUE(other);
  EXPECT_NE(other->spec().episode_id(), l1->spec().episode_id());
  EXPECT_EQ(other->spec().attempt(), 1u);
}

TEST(LeaseTable, FewerFailuresCompleteWithTheLastAttemptsChunksOnly) {
  LeaseTable t(3);
  t.add_episode({});
  auto l1 = t.issue("w1", 0, 100);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l1, 0, 0, 5)), ChunkVerdict::kAccepted);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l1, 2, 10, 5)), ChunkVerdict::kOutOfOrder);
  auto l2 = t.issue("w2", 0, 100);
  EXPECT_EQ(t.on_chunk("w2", chunk(*l2, 0, 0, 3)), ChunkVerdict::kAccepted);
  EXPECT_EQ(t.worker_error("w2", "ENV_FAILURE flaky").size(), 1u);
  auto l3 = t.issue("w3", 0, 100);
  ASSERT_TRUE(l3);
  EXPECT_EQ(l3->spec().attempt(), 3u);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l1, 1, 5, 5)), ChunkVerdict::kStaleAttempt);
  EXPECT_EQ(t.on_chunk("w3", chunk(*l3, 0, 0, 7)), ChunkVerdict::kAccepted);
  std::optional<CompletedEpisode> done;
  EXPECT_EQ(t.on_summary("w3", summary(*l3, 1, 7), &done), ChunkVerdict::kAccepted);
  ASSERT_TRUE(done);
  ASSERT_EQ(done->chunks.size(), 1u);
  EXPECT_EQ(done->chunks[0].attempt(), 3u);
  EXPECT_EQ(done->chunks[0].frames_size(), 7);
  EXPECT_EQ(t.abandoned(), 0u);
  EXPECT_TRUE(t.take_abandoned().empty());
}

// What the integration tests do to workers (SIGKILL mid-episode, a restart with the same id) costs an episode
// one attempt; with the shipped default it is still reissued and completes.
TEST(LeaseTable, KilledWorkersWithinTheDefaultCapStillComplete) {
  const uint32_t cap = RunConfig().learner().max_episode_attempts();
  ASSERT_EQ(cap, 3u);
  LeaseTable t(cap);
  t.add_episode({});
  for (uint32_t k = 1; k < cap; ++k) {
    auto l = t.issue("w1", 0, 100);
    ASSERT_TRUE(l);
    EXPECT_EQ(t.on_chunk("w1", chunk(*l, 0, 0, 5)), ChunkVerdict::kAccepted);
    EXPECT_EQ(t.worker_lost("w1", "it restarted").size(), 1u);  // same id, a new process
  }
  auto l = t.issue("w1", 0, 100);
  ASSERT_TRUE(l);
  EXPECT_EQ(l->spec().attempt(), cap);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l, 0, 0, 5)), ChunkVerdict::kAccepted);
  std::optional<CompletedEpisode> done;
  EXPECT_EQ(t.on_summary("w1", summary(*l, 1, 5), &done), ChunkVerdict::kAccepted);
  EXPECT_TRUE(done);
  EXPECT_EQ(t.abandoned(), 0u);
}

TEST(LeaseTable, CapOfOneAbandonsAtTheFirstFailure) {
  LeaseTable t(1);
  t.add_episode({});
  auto l = t.issue("w1", 0, 100);
  EXPECT_TRUE(t.confirm("w1", l->lease_id()));
  EXPECT_TRUE(t.worker_lost("w1", "heartbeat timeout").empty());
  EXPECT_EQ(t.abandoned(), 1u);
  EXPECT_EQ(t.reissued(), 0u);
  EXPECT_EQ(t.take_abandoned().at(0).reason(), "worker lost: heartbeat timeout");
}

// A lease refused by a busy worker, lost on the way or answered by a stale Ready says nothing about the
// episode: after a learner restart these come in bursts, all on the episode first in the queue.
TEST(LeaseTable, LeasesNeverStartedDoNotCount) {
  LeaseTable t(2);
  const uint64_t id = t.add_episode({});
  for (int k = 0; k < 10; ++k) {
    auto l = t.issue("w1", 0, 10);
    ASSERT_TRUE(l);
    const size_t reissued = k % 3 == 0 ? t.worker_error("w1", "BAD_LEASE worker is busy with lease 3").size()
                            : k % 3 == 1 ? t.worker_lost("w1", "it is idle but held a lease").size()
                                         : t.expire(11).size();
    EXPECT_EQ(reissued, 1u);
  }
  EXPECT_EQ(t.abandoned(), 0u);
  EXPECT_EQ(t.reissued(), 10u);
  // Started attempts count: the second one that fails abandons it, and the line says what else happened.
  for (int k = 0; k < 2; ++k) {
    auto l = t.issue("w1", 0, 10);
    ASSERT_TRUE(t.confirm("w1", l->lease_id()));
    t.worker_error("w1", "ENV_FAILURE boom");
  }
  auto gone = t.take_abandoned();
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0].spec.episode_id(), id);
  EXPECT_EQ(gone[0].spec.attempt(), 12u);
  EXPECT_EQ(gone[0].failures.size(), 2u);
  EXPECT_EQ(gone[0].never_started, 10u);
  const std::string line = describe(gone[0]);
  EXPECT_NE(line.find("after 2 failed attempts"), std::string::npos) << line;
  EXPECT_NE(line.find("(every attempt the same); 10 more leases were never started"), std::string::npos)
      << line;
}
