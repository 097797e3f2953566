// The lease table: issue, expire, reissue, drop duplicates and stale attempts, complete exactly once.
#include <gtest/gtest.h>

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
  LeaseTable t;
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
  LeaseTable t;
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
  LeaseTable t;
  t.add_episode({});
  t.add_episode({});
  auto a = t.issue("w1", 0, 100);
  EXPECT_EQ(t.worker_lost("w1").size(), 1u);
  EXPECT_TRUE(t.worker_lost("w1").empty());
  auto b = t.issue("w2", 1, 100);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->spec().episode_id(), a->spec().episode_id());  // the reissued one goes first
  EXPECT_NE(b->lease_id(), a->lease_id());
}

TEST(LeaseTable, GapBreaksTheAttempt) {
  LeaseTable t;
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
  LeaseTable t;
  t.add_episode({});
  auto l = t.issue("w1", 0, 100);
  EXPECT_EQ(t.on_chunk("w1", chunk(*l, 0, 0, 5)), ChunkVerdict::kAccepted);
  std::optional<CompletedEpisode> done;
  EXPECT_EQ(t.on_summary("w1", summary(*l, 2, 10), &done), ChunkVerdict::kOutOfOrder);
  EXPECT_FALSE(done);
  EXPECT_EQ(t.queued(), 1u);
}
