// The lease table: which episode each worker holds, until when, and which of its chunks were accepted.
//
// An episode is leased to one worker at a time as (episode_id, attempt). Chunks are accepted only from the
// current attempt, in order, once each (duplicates dropped by (episode, attempt, chunk_index)). A lease that
// expires or whose worker is lost is reissued with attempt + 1, and the chunks of the lost attempt are thrown
// away, so they never reach training data. Pure logic, clock passed in: unit-testable without sockets.
#pragma once
#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wire.pb.h"

namespace fishrl {

struct CompletedEpisode {
  wire::EpisodeSpec spec;  // with the accepted attempt
  std::vector<wire::FrameChunk> chunks;
  wire::EpisodeSummary summary;
  std::string worker;
};

enum class ChunkVerdict {
  kAccepted,
  kDuplicate,     // same (episode, attempt, chunk_index) seen: dropped silently
  kStaleAttempt,  // an attempt that was reissued: dropped
  kUnknownLease,  // no such lease (finished, or never issued)
  kWrongWorker,   // the lease belongs to another worker
  kOutOfOrder,    // a gap in chunk_index or steps: the attempt is broken and reissued
};
const char* to_string(ChunkVerdict v);

class LeaseTable {
 public:
  // Queues an episode; returns its id. `max_attempts` bounds reissues of an episode that kills workers.
  uint64_t add_episode(wire::EpisodeSpec spec);

  // Leases the next queued episode to `worker`, or nothing if the queue is empty.
  std::optional<wire::Lease> issue(const std::string& worker, double now_s, double lease_timeout_s);

  // Takes one chunk from `worker`; buffers it if accepted.
  ChunkVerdict on_chunk(const std::string& worker, const wire::FrameChunk& chunk);

  // Takes the summary; when it matches what was received, the episode completes and is returned.
  ChunkVerdict on_summary(const std::string& worker, const wire::EpisodeSummary& s,
                          std::optional<CompletedEpisode>* done);

  // Reissues leases whose deadline passed; returns the episode ids reissued.
  std::vector<uint64_t> expire(double now_s);

  // The worker is gone (heartbeat timeout, restart, error): its lease is reissued. Returns episode ids.
  std::vector<uint64_t> worker_lost(const std::string& worker);

  // Episode ids start after `n` (a resumed run continues the numbering of its capture).
  void start_ids_after(uint64_t n) { next_episode_id_ = std::max(next_episode_id_, n + 1); }

  // Drops every queued (not leased) episode; used when the job no longer needs them.
  void clear_queue() { queue_.clear(); }

  // The lease a worker holds, if any.
  std::optional<uint64_t> lease_of(const std::string& worker) const;
  // A worker reports it is running `lease_id`: refresh nothing, just confirm it is ours.
  bool holds(const std::string& worker, uint64_t lease_id) const;

  size_t queued() const { return queue_.size(); }
  size_t in_flight() const { return leases_.size(); }
  uint64_t completed() const { return completed_; }
  uint64_t reissued() const { return reissued_; }
  uint64_t dropped_chunks() const { return dropped_chunks_; }

 private:
  struct Episode {
    wire::EpisodeSpec spec;
    uint32_t attempt = 0;
    uint64_t lease_id = 0;  // 0 when not leased
    std::vector<wire::FrameChunk> chunks;
    uint32_t next_step = 0;
    bool done = false;
  };
  struct LeaseEntry {
    uint64_t episode_id;
    uint32_t attempt;
    std::string worker;
    double deadline_s;
  };
  void requeue(uint64_t lease_id);

  uint64_t next_episode_id_ = 1, next_lease_id_ = 1;
  std::map<uint64_t, Episode> episodes_;
  std::deque<uint64_t> queue_;
  std::map<uint64_t, LeaseEntry> leases_;
  std::map<std::string, uint64_t> by_worker_;
  uint64_t completed_ = 0, reissued_ = 0, dropped_chunks_ = 0;
};

}  // namespace fishrl
