// Runs one leased episode: builds the environment and the acting policy, steps until the episode ends or
// is cancelled, and emits FrameChunks of `chunk_frames` frames and then the EpisodeSummary.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "acting_policy.h"
#include "env.h"
#include "wire.pb.h"

namespace fishrl {

// Builds a network policy from verified weights; supplied by the worker (LibTorch lives behind it).
using NetworkPolicyFactory = std::function<std::unique_ptr<ActingPolicy>(
    const wire::Weights& w, const wire::NetworkPolicy& spec, const Env& env)>;

struct RunnerHooks {
  std::function<void(wire::Envelope&&)> emit;             // hands a message to the I/O thread
  const std::atomic<bool>* cancel = nullptr;              // set by the I/O thread to abandon the episode
  std::atomic<uint64_t>* progress = nullptr;              // steps done, for heartbeats
  std::function<const wire::Weights*(uint64_t)> weights;  // the policy cache
  NetworkPolicyFactory network;
  EnvRuntime env_runtime;  // the worker's --threads
};

// Returns normally in every case; failures (bad spec, env error) are emitted as an Error naming the lease.
void run_episode(const wire::Lease& lease, const RunnerHooks& hooks);

}  // namespace fishrl
