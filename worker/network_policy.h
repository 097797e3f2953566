// Network policies on the worker: the adapter from verified weights to an ActingPolicy (LibTorch inside).
#pragma once
#include "episode_runner.h"

namespace fishrl {

// Factory the worker daemon uses for leases that name a network policy.
NetworkPolicyFactory network_policy_factory();

// One intra-op thread per worker process: one worker per core.
void init_worker_threads();

}  // namespace fishrl
