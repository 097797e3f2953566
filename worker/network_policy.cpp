#include "network_policy.h"

namespace fishrl {

// Filled in when the actor-critic library lands; until then network leases are refused with an Error.
NetworkPolicyFactory network_policy_factory() { return {}; }

void init_worker_threads() {}

}  // namespace fishrl
