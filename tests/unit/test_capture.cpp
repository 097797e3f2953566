// Capture files: write/read, torn tail reported and skipped, corruption inside reported with its offset.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "capture.h"
#include "capture_episodes.h"

using namespace fishrl;
namespace fs = std::filesystem;

static std::string tmp_path(const std::string& name) {
  return (fs::temp_directory_path() / (name + "-" + std::to_string(getpid()) + ".fishrec")).string();
}

static capture::Record chunk_record(uint64_t ep, uint32_t attempt, uint32_t index, int frames, float reward) {
  capture::Record r;
  auto* c = r.mutable_chunk();
  c->set_episode_id(ep);
  c->set_attempt(attempt);
  c->set_chunk_index(index);
  for (int i = 0; i < frames; ++i) {
    auto* f = c->add_frames();
    f->set_step(index * frames + i);
    f->add_obs(float(i));
    f->set_reward(reward);
  }
  return r;
}

static capture::Record summary_record(uint64_t ep, uint32_t attempt, uint32_t chunks) {
  capture::Record r;
  r.mutable_summary()->set_episode_id(ep);
  r.mutable_summary()->set_attempt(attempt);
  r.mutable_summary()->set_chunks(chunks);
  return r;
}

static void write_sample(const std::string& p) {
  fs::remove(p);
  CaptureWriter w(p);
  w.append(chunk_record(1, 1, 0, 10, 1.f));
  w.append(chunk_record(2, 1, 0, 10, 5.f));  // attempt 1 of episode 2 is lost
  w.append(chunk_record(1, 1, 1, 10, 1.f));
  w.append(summary_record(1, 1, 2));
  w.append(chunk_record(2, 2, 0, 10, 2.f));
  w.append(summary_record(2, 2, 1));
}

TEST(Capture, WriteReadEpisodes) {
  const auto p = tmp_path("cap-rw");
  write_sample(p);
  std::vector<CapturedEpisode> eps;
  auto st = read_captured_episodes(p, [&](CapturedEpisode&& e) { eps.push_back(std::move(e)); });
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_EQ(st.records, 6u);
  EXPECT_EQ(st.torn_tail_offset, -1);
  EXPECT_TRUE(st.corruptions.empty());
  EXPECT_EQ(eps[0].frames(), 20u);
  EXPECT_DOUBLE_EQ(eps[0].frame_return(), 20.0);
  EXPECT_DOUBLE_EQ(eps[1].frame_return(), 20.0);  // only attempt 2's chunk: 10 x 2
  EXPECT_EQ(st.orphan_chunks, 1u);
  fs::remove(p);
}

TEST(Capture, EpisodeFilterDeliversOnlyTheNamedEpisodes) {
  const auto p = tmp_path("cap-only");
  write_sample(p);
  std::vector<CapturedEpisode> eps;
  const std::set<uint64_t> only = {2};
  auto st = read_captured_episodes(
      p, [&](CapturedEpisode&& e) { eps.push_back(std::move(e)); }, &only);
  ASSERT_EQ(eps.size(), 1u);
  EXPECT_EQ(eps[0].summary.episode_id(), 2u);
  EXPECT_DOUBLE_EQ(eps[0].frame_return(), 20.0);  // still only the accepted attempt's chunk
  EXPECT_EQ(st.episodes, 1u);
  EXPECT_EQ(st.skipped_episodes, 1u);
  EXPECT_EQ(st.frames, 20u);  // the kept chunks: both attempts of episode 2
  EXPECT_EQ(st.orphan_chunks, 1u);
  const std::set<uint64_t> none;
  EXPECT_EQ(read_captured_episodes(
                p, [](CapturedEpisode&&) { FAIL(); }, &none)
                .skipped_episodes,
            2u);
  fs::remove(p);
}

TEST(Capture, TornTailIsReportedAndSkipped) {
  const auto p = tmp_path("cap-torn");
  write_sample(p);
  const auto full = fs::file_size(p);
  uint64_t last_start = 0;
  {
    CaptureReader r(p);
    capture::Record rec;
    for (int i = 0; i < 5; ++i) r.next(&rec);
    last_start = r.offset();
  }
  // Every cut inside the last record is a torn tail: the first 5 records still read.
  for (uintmax_t cut = 1; cut < full - last_start; ++cut) {
    write_sample(p);
    fs::resize_file(p, full - cut);
    CaptureReader r(p);
    capture::Record rec;
    int n = 0;
    while (r.next(&rec)) ++n;
    EXPECT_EQ(n, 5) << "cut " << cut;
    EXPECT_GT(r.torn_tail_offset(), 0) << "cut " << cut;
    EXPECT_TRUE(r.corruptions().empty());
  }
  // Appending after a torn tail cuts it off first, so the file stays valid.
  {
    CaptureWriter w(p);
    EXPECT_EQ(w.records(), 5u);
    w.append(summary_record(2, 2, 1));
  }
  CaptureReader r(p);
  capture::Record rec;
  int n = 0;
  while (r.next(&rec)) ++n;
  EXPECT_EQ(n, 6);
  EXPECT_EQ(r.torn_tail_offset(), -1);
  fs::remove(p);
}

TEST(Capture, CorruptionInsideIsReportedWithOffsetAndResynced) {
  const auto p = tmp_path("cap-bad");
  write_sample(p);
  // Find the offset of record 2 by reading.
  uint64_t off2 = 0;
  {
    CaptureReader r(p);
    capture::Record rec;
    r.next(&rec);
    off2 = r.offset();
  }
  {
    std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(off2 + 20);
    f.put('\x7f');
  }
  CaptureReader r(p);
  capture::Record rec;
  int n = 0;
  while (r.next(&rec)) ++n;
  EXPECT_EQ(n, 5);  // one record lost, the rest found again
  ASSERT_EQ(r.corruptions().size(), 1u);
  EXPECT_EQ(r.corruptions()[0].offset, off2);
  EXPECT_EQ(r.torn_tail_offset(), -1);
  fs::remove(p);
}

TEST(Capture, NotACaptureFile) {
  const auto p = tmp_path("cap-not");
  std::ofstream(p) << "hello world, not a capture";
  EXPECT_THROW(CaptureReader r(p), std::runtime_error);
  fs::remove(p);
}
