// The developed flow around the straight fish, computed once per physics configuration and kept on disk,
// so no episode pays for the spin-up twice (on this machine; each machine keeps its own cache).
#pragma once
#include <functional>
#include <string>

#include "cfd/flow.h"
#include "config.pb.h"

namespace fishrl::fish {

// Where the cache lives: set_spin_up_cache_dir(dir) for this process ("" disables the disk cache), else
// $FISHRL_CACHE_DIR, else $XDG_CACHE_HOME/fishrl, else $HOME/.cache/fishrl.
void set_spin_up_cache_dir(const std::string& dir);
std::string spin_up_cache_dir();

// The cache key: every FishConfig field that changes the straight fish's developed flow, and a
// fingerprint of the solver itself (a few steps of a tiny moving-fish problem, hashed), so a changed
// solver or build never reuses another's fields.
std::string spin_up_key(const FishConfig& cfg);
uint64_t solver_fingerprint();

// The developed flow for cfg: from memory (this process), from disk, or computed by `spin_up` and
// stored (atomically: temp file then rename, so concurrent workers on one machine cannot tear it). A
// corrupt or mismatched file is logged and replaced. spin_up must leave the flow at its end time.
struct SpinUpResult {
  cfd::Flow::Snapshot snapshot;
  enum class Source { Memory, Disk, Computed } source;
};
// forget_spin_up_memory(): drop this process's in-memory copies (tests; the disk cache stays).
void forget_spin_up_memory();
SpinUpResult developed_flow(const FishConfig& cfg, const std::function<cfd::Flow::Snapshot()>& spin_up);

}  // namespace fishrl::fish
