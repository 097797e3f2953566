// The worker daemon: a DEALER socket on the I/O thread (heartbeats, leases, weights, reconnect with
// back-off) and one episode at a time on a thread of its own, so a CFD step of seconds never silences it.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "curve_keys.h"
#include "episode_runner.h"

namespace fishrl {

// Heartbeat interval, liveness, reconnect back-off and message size are not options: the worker takes them
// from the learner's heartbeats (common/worker_network.h), the schema's defaults until the first arrives.
struct WorkerOptions {
  std::string endpoint = "tcp://127.0.0.1:5555";
  std::string id;              // routing id; default host:pid
  bool persist = false;        // on Shutdown keep waiting for a next learner instead of exiting
  double status_every_s = 30;  // the status line, while working or when a counter moved
  std::function<void(uint64_t version)> on_weights;  // called on the I/O thread when a version is stored
  // CURVE (the learner's network.curve): this worker's key pair and the learner's public key; unset: plain
  // TCP.
  std::optional<CurveKeyPair> curve_key;
  std::string curve_server_key;
  EnvRuntime
      env_runtime;  // --threads: flow-solver threads of each episode (this machine's, not the config's)
};

// The loop is the ZeroMQ guide's Paranoid Pirate worker: poll, handle each message, heartbeat when due,
// and after a silence of the learner back off and reconnect on a new socket.
class WorkerDaemon {
 public:
  explicit WorkerDaemon(WorkerOptions opt, NetworkPolicyFactory network = {});
  ~WorkerDaemon();
  // Serves until Shutdown (unless persist) or stop(); returns the exit code (0).
  int run();
  void stop() { stop_.store(true); }  // async-signal-safe

 private:
  struct Impl;
  std::atomic<bool> stop_{false};
  std::unique_ptr<Impl> impl_;
};

// Default worker id: "hostname:pid".
std::string default_worker_id();

}  // namespace fishrl
