// Checkpoint files (no LibTorch here): DIR/ckpt_<iteration, 9 digits>.fishckpt, the last K kept, plus
// DIR/best.fishckpt. Every file is written atomically: DIR/.name.tmp, fsync, rename over name, fsync DIR; a
// crash leaves either the old file or the new one, never a torn one. Contents: see learner_state.h
// (encode_checkpoint).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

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

}  // namespace fishrl::ppo
