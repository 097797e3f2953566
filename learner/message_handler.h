// The learner's message handler: one decoded message in, state updated, replies out. No sockets here,
// so the fuzz test and the unit tests drive it directly.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "config.pb.h"
#include "job.h"
#include "lease_table.h"
#include "rate_limit.h"
#include "wire.h"
#include "worker_registry.h"

namespace fishrl {

struct Outgoing {
  std::string to;  // routing id
  wire::Envelope env;
};

// Where accepted data goes: the capture file and the job. Called in acceptance order.
struct AcceptSink {
  std::function<void(const wire::FrameChunk&)> chunk;
  std::function<void(CompletedEpisode&&)> episode;
};

struct HandlerStats {
  uint64_t messages = 0, bad_messages = 0, frames_accepted = 0, chunks_dropped = 0;
  uint64_t episodes_accepted = 0, episodes_abandoned = 0, workers_lost = 0, leases_issued = 0,
           weights_sent = 0;
};

// What the learner knows of one worker over the whole run (status.json), kept after it is purged.
struct WorkerRecord {
  std::string host;
  uint32_t pid = 0;
  bool connected = false;
  uint64_t episodes = 0, lost = 0, reissued = 0;
};

class MessageHandler {
 public:
  MessageHandler(const RunConfig& cfg, WorkerRegistry& registry, LeaseTable& table, Job& job,
                 AcceptSink sink);

  // One message from `peer`. Never throws on bad input: faults are counted, logged (rate-limited) and,
  // where the peer can act on it, answered with an Error.
  void handle(const std::string& peer, const void* data, size_t size, double now_s,
              std::vector<Outgoing>& out);

  // Timers, in this order: purge silent workers (their leases are reissued), expire leases, tell the job of
  // abandoned episodes, poll the job, broadcast new weights, hand out work, heartbeat workers we have not
  // sent to for an interval.
  void tick(double now_s, std::vector<Outgoing>& out);

  // Tells every registered worker the run is over.
  void shutdown_all(const std::string& reason, std::vector<Outgoing>& out);

  const HandlerStats& stats() const { return stats_; }
  // Every worker seen this run, by routing id (at most kMaxRecords; the oldest gone ones are forgotten).
  const std::map<std::string, WorkerRecord>& worker_records() const { return records_; }
  static constexpr size_t kMaxRecords = 10000;
  const LogRateLimiter& faults() const { return faults_; }

 private:
  void fault(const std::string& kind, const std::string& peer, const std::string& detail);
  // A heartbeat with the newest weights version and the run's worker network settings.
  wire::Envelope heartbeat() const;
  void send(std::vector<Outgoing>& out, const std::string& to, wire::Envelope&& env, double now_s);
  void send_error(std::vector<Outgoing>& out, const std::string& to, wire::Error::Code code,
                  const std::string& msg, uint64_t lease_id, double now_s);
  void on_hello(const std::string& peer, const wire::Hello& h, double now_s, std::vector<Outgoing>& out);
  void on_heartbeat(WorkerEntry& w, const wire::Heartbeat& h, double now_s, std::vector<Outgoing>& out);
  void on_ready(WorkerEntry& w, double now_s, std::vector<Outgoing>& out);
  void on_worker_error(const std::string& peer, const wire::Error& e);
  void on_chunk(const std::string& peer, const wire::FrameChunk& c, double now_s, std::vector<Outgoing>& out);
  void on_summary(const std::string& peer, const wire::EpisodeSummary& s, double now_s,
                  std::vector<Outgoing>& out);
  void on_weights_request(const std::string& peer, uint64_t version, double now_s,
                          std::vector<Outgoing>& out);
  void lost(const std::string& worker, const std::string& why);
  // The parts of tick(), in its order.
  void purge_dead_workers(double now_s);
  void expire_leases(double now_s);
  void publish_weights_if_new(double now_s, std::vector<Outgoing>& out);
  void dispatch_to_ready_workers(double now_s, std::vector<Outgoing>& out);
  void heartbeat_quiet_workers(double now_s, std::vector<Outgoing>& out);
  // Logs each episode the table abandoned, with what to do, and hands it to the job.
  void report_abandoned();
  // Leases the next queued episode to a ready worker; false if the queue is empty.
  bool dispatch(const std::string& id, double now_s, std::vector<Outgoing>& out);

  RunConfig cfg_;
  WorkerRegistry& registry_;
  LeaseTable& table_;
  Job& job_;
  AcceptSink sink_;
  LogRateLimiter faults_;
  HandlerStats stats_;
  double heartbeat_s_, dead_after_s_;
  NetworkConfig worker_network_;  // what every heartbeat tells the workers (common/worker_network.h)
  uint64_t broadcast_version_ = 0;
  std::map<std::string, WorkerRecord> records_;
};

// A routing id made printable for logs (hex for non-printable bytes, truncated).
std::string printable_peer(const std::string& id);

}  // namespace fishrl
