// The lease table: which episode each worker holds, until when, and which of its chunks were accepted.
//
// An episode is leased to one worker at a time as (episode_id, attempt). Chunks are accepted only from the
// current attempt, in order, once each (duplicates dropped by (episode, attempt, chunk_index)). An attempt
// fails when its lease expires, its worker is lost, its worker reports an error, or its chunk stream breaks;
// it is then reissued with attempt + 1, and its chunks are thrown away, so they never reach training data.
// After `max_attempts` failed attempts the episode is abandoned instead: it leaves the table with its
// chunks, and take_abandoned() hands it to the job. Pure logic, clock passed in: unit-testable without
// sockets.
//
// What counts toward the cap is an attempt the worker started (it confirmed the lease with a heartbeat or
// sent a chunk of it) and that then failed, whatever the kind. A lost worker or an expired lease does not
// prove the episode is at fault (a worker killed from outside, a machine restarted), but it is the only sign
// of the episodes that are: one that crashes its worker (a solver fault, the OOM killer) shows up as "worker
// lost", one that hangs as "lease expired", and reissued without bound such an episode takes down or ties up
// one worker after another and the job never ends. Outside events seldom hit the same episode `max_attempts`
// times; when they do, the abandon warning says which setting to raise. A lease the worker never started (it
// was busy with another learner's lease, the Lease was lost on the way, a stale Ready) says nothing about the
// episode and is reissued freely: after a learner restart such refusals come in bursts, and as a reissued
// episode goes first in the queue they would all land on one episode.
#pragma once
#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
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

// Why an attempt failed (counted alike toward the cap; the kind chooses the advice given when abandoning).
enum class AttemptFailure {
  kLeaseExpired,  // no summary before the lease's deadline
  kWorkerLost,    // heartbeat timeout, a restart, a Ready from a worker we think is busy
  kWorkerError,   // the worker reports the episode failed: its env threw, its policy cannot be built
  kBrokenStream,  // a chunk out of order, or a summary that does not match the chunks received
};
const char* to_string(AttemptFailure f);

struct FailedAttempt {
  AttemptFailure kind;
  std::string detail;
};

struct AbandonedEpisode {
  wire::EpisodeSpec spec;               // with its last attempt
  std::vector<FailedAttempt> failures;  // one per started attempt, oldest first; never empty
  uint32_t never_started = 0;           // leases of it that failed before their worker started them
  // The last failure as "kind: detail", what a job records.
  std::string reason() const;
};

// One line for the log: the episode and its spec, every failure, and what the user can do about it.
std::string describe(const AbandonedEpisode& a);

class LeaseTable {
 public:
  // `max_attempts` >= 1 (learner.max_episode_attempts): failed started attempts before an episode is
  // abandoned.
  explicit LeaseTable(uint32_t max_attempts) : max_attempts_(std::max<uint32_t>(1, max_attempts)) {}

  // Queues an episode; returns its id.
  uint64_t add_episode(wire::EpisodeSpec spec);

  // Leases the next queued episode to `worker`, or nothing if the queue is empty.
  std::optional<wire::Lease> issue(const std::string& worker, double now_s, double lease_timeout_s);

  // Takes one chunk from `worker`; buffers it if accepted.
  ChunkVerdict on_chunk(const std::string& worker, const wire::FrameChunk& chunk);

  // Takes the summary; when it matches what was received, the episode completes and is returned.
  ChunkVerdict on_summary(const std::string& worker, const wire::EpisodeSummary& s,
                          std::optional<CompletedEpisode>* done);

  // Fails the attempts whose deadline passed; returns the episode ids reissued (not those abandoned).
  // Like every failure below, it counts toward the cap only if the worker had started the attempt.
  std::vector<uint64_t> expire(double now_s);

  // The worker is gone (heartbeat timeout, restart): its attempt fails. Returns the episode ids reissued.
  std::vector<uint64_t> worker_lost(const std::string& worker, const std::string& why);

  // The worker reports that its attempt failed (the message says why). Returns the episode ids reissued.
  std::vector<uint64_t> worker_error(const std::string& worker, const std::string& message);

  // The episodes abandoned since the last call, oldest first.
  std::vector<AbandonedEpisode> take_abandoned() { return std::exchange(abandoned_list_, {}); }

  // The id the next add_episode gives (ids are consecutive), so a caller can tell which episodes a job added.
  uint64_t next_episode_id() const { return next_episode_id_; }
  // Episode ids start after `n` (a resumed run continues the numbering of its capture).
  void start_ids_after(uint64_t n) { next_episode_id_ = std::max(next_episode_id_, n + 1); }
  // Lease ids start after `n`: a restarted learner must not reuse the ids its workers still run, or their
  // heartbeats would confirm (and their chunks name) a new lease that happens to have the same id.
  void start_lease_ids_after(uint64_t n) { next_lease_id_ = std::max(next_lease_id_, n + 1); }

  // The lease a worker holds, if any.
  std::optional<uint64_t> lease_of(const std::string& worker) const;
  // Whether `worker` holds `lease_id`.
  bool holds(const std::string& worker, uint64_t lease_id) const;
  // The worker says it runs `lease_id` (a heartbeat or Hello naming it): from now on a failure of that
  // attempt counts toward the cap. Returns false, and marks nothing, if the worker does not hold that lease.
  bool confirm(const std::string& worker, uint64_t lease_id);

  size_t queued() const { return queue_.size(); }
  size_t in_flight() const { return leases_.size(); }
  uint64_t completed() const { return completed_; }
  uint64_t reissued() const { return reissued_; }
  uint64_t abandoned() const { return abandoned_; }
  // The lowest episode id neither accepted nor abandoned (next_episode_id() when there is none): every
  // episode below it is resolved, so a table written in id order can take their rows.
  uint64_t first_unresolved_episode() const;

 private:
  struct Episode {
    wire::EpisodeSpec spec;
    uint32_t attempt = 0;
    uint64_t lease_id = 0;  // 0 when not leased
    std::vector<wire::FrameChunk> chunks;
    uint32_t next_step = 0;
    bool done = false;
    std::vector<FailedAttempt> failures;
    uint32_t never_started = 0;
  };
  struct LeaseEntry {
    uint64_t episode_id;
    uint32_t attempt;
    std::string worker;
    double deadline_s, timeout_s;
    bool started = false;  // confirmed by the worker, or a chunk of it arrived
  };
  // Ends the lease's attempt: the episode is reissued (returns its id) or abandoned (returns nothing).
  std::optional<uint64_t> fail(uint64_t lease_id, AttemptFailure kind, std::string detail);

  uint32_t max_attempts_;
  uint64_t next_episode_id_ = 1, next_lease_id_ = 1;
  mutable uint64_t unresolved_from_ = 0;  // first_unresolved_episode's last answer
  std::map<uint64_t, Episode> episodes_;
  std::deque<uint64_t> queue_;
  std::map<uint64_t, LeaseEntry> leases_;
  std::map<std::string, uint64_t> by_worker_;
  std::vector<AbandonedEpisode> abandoned_list_;
  uint64_t completed_ = 0, reissued_ = 0, abandoned_ = 0;
};

}  // namespace fishrl
