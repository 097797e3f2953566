// Checkpoint files (no LibTorch here): DIR/ckpt_<iteration, 9 digits>.fishckpt, the last K kept, plus
// DIR/best.fishckpt. Every file is written atomically: DIR/.name.tmp, fsync, rename over name, fsync DIR; a
// crash leaves either the old file or the new one, never a torn one. Contents: see learner_state.h
// (encode_checkpoint). The acting side reads the policy alone from a checkpoint: load_checkpoint_policy.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "config.pb.h"
#include "env_shape.h"

namespace fishrl::ppo {

void write_file_atomic(const std::string& path, std::string_view bytes);  // throws std::runtime_error
std::string read_file(const std::string& path);                           // throws std::runtime_error

std::string checkpoint_path(const std::string& dir, uint64_t iteration);
std::string best_checkpoint_path(const std::string& dir);
std::vector<std::string> list_checkpoints(
    const std::string& dir);                            // ckpt_* only, oldest (lowest iteration) first
std::string latest_checkpoint(const std::string& dir);  // "" if there is none
void prune_checkpoints(const std::string& dir,
                       uint32_t keep_last);  // deletes all but the newest keep_last ckpt_*
// dir_or_file itself, or the latest ckpt_* when it is a directory; throws std::runtime_error if it has none.
std::string checkpoint_file(const std::string& dir_or_file);

// What acting needs from a checkpoint, read straight from the file (no optimizer, no learner): the weights
// blob a worker is sent (observation normaliser included) and the learner's weights version at the save.
struct CheckpointPolicy {
  std::string blob;
  uint64_t version = 0;  // the learner's count; a wire version is one more
};
// The same blob and version as PpoLearner::load_checkpoint then weights_blob() and version(). `policy` and
// `shape` must give the checkpoint's architecture. Throws std::runtime_error (no checkpoint, corrupt, other
// architecture).
CheckpointPolicy load_checkpoint_policy(const std::string& dir_or_file, const PolicyConfig& policy,
                                        const EnvShape& shape);

}  // namespace fishrl::ppo
