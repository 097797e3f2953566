// The learner daemon: one ROUTER socket, the worker registry, the lease table, the capture, and a job.
#pragma once
#include <atomic>
#include <memory>
#include <string>

#include "config.pb.h"
#include "job.h"

namespace fishrl {

class LearnerDaemon {
 public:
  // `run_dir` is created if missing; the resolved config is written there as config.pbtxt.
  LearnerDaemon(RunConfig cfg, std::string run_dir, std::unique_ptr<Job> job);
  ~LearnerDaemon();
  // Serves until the job is done (returns 0), the job fails (Job::failure; returns 1) or stop() is called
  // (flushes, returns 0). Throws only for setup errors (cannot bind, cannot write the run directory), with a
  // message naming what and why.
  int run();
  // Async-signal-safe.
  void stop() { stop_.store(true); }
  // The endpoint actually bound (resolves tcp://host:* to the port chosen), valid once run() started.
  std::string endpoint() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stop_{false};
};

}  // namespace fishrl
