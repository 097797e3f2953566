// A job: what the learner wants done (episodes to queue, what to do with finished ones, when to stop).
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "config.pb.h"
#include "lease_table.h"
#include "wire.pb.h"

namespace fishrl {

// How far a job is: its stage (a pipeline's current stage, else the job's name), the fraction done and the
// time left (-1: unknown).
struct JobProgress {
  std::string stage;
  double fraction = -1, eta_s = -1;
};

class Job {
 public:
  virtual ~Job() = default;
  virtual std::string name() const = 0;
  // Called every loop turn: queue more episodes, start or finish training. Must not block for long
  // (heartbeats stop while it runs); long work runs on a thread of the job's own.
  virtual void poll(LeaseTable& table, double now_s) = 0;
  // One episode completed and was accepted (its chunks are already in the capture).
  virtual void on_episode(CompletedEpisode&& ep) = 0;
  // One episode failed learner.max_episode_attempts started attempts and will never complete (the lease
  // table logged why); `reason` is its last failure. A job that waits for it must stop waiting: run another
  // episode in its place, or count it as failed.
  virtual void on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) = 0;
  virtual bool done() const = 0;
  // Why the job cannot succeed (the episodes it needs were abandoned), empty while it can: the daemon then
  // stops it (on_shutdown still runs) and exits 1 with this as the reason.
  virtual std::string failure() const { return {}; }
  // Weights by version for workers that ask; null if unknown. Latest 0 = the job uses no network.
  virtual const wire::Weights* weights(uint64_t version) const { return nullptr; }
  virtual uint64_t latest_weights_version() const { return 0; }
  // One line for the terminal: iteration, episodes, frames/s, mean return, ETA.
  virtual std::string status(double now_s) const = 0;
  // The same for RUN/status.json.
  virtual JobProgress progress(double now_s) const { return {name(), -1, -1}; }
  // SIGTERM or done: save what must survive (checkpoints).
  virtual void on_shutdown() {}
};

// " NAME N" for a status line, empty when N is 0: the line stays short in the normal case.
inline std::string count_note(const std::string& name, uint64_t n) {
  return n ? " " + name + " " + std::to_string(n) : "";
}
inline std::string abandoned_note(uint64_t n) { return count_note("abandoned", n); }

// ROLLOUT (rollout_job.cpp): `job.episodes` episodes of the fixed policy (or gait) in the config; the job
// ends when all are accepted or abandoned, and fails if any was abandoned. Here, with the interface, because
// it is the job that needs nothing but the service: tests and benchmarks drive the daemon with it.
std::unique_ptr<Job> make_rollout_job(const RunConfig& cfg);

}  // namespace fishrl
