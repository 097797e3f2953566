// Weight blobs: the bytes that carry a policy from learner to worker (and into checkpoints), self-checking.
//
// Layout (little endian): magic "FRW1" | u32 architecture hash | u64 payload size | u32 crc32c(payload) |
// payload. The payload is torch::save of the ActorCritic module (parameters and buffers, observation
// normaliser included). No LibTorch in this header.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "config.pb.h"

namespace fishrl::policy {

// One line naming everything that fixes the module tree and its input/output mapping: arch, sizes, dims,
// squash and action box. Two policies can exchange weights iff their architecture strings are equal.
std::string architecture_string(const PolicyConfig& cfg, int obs_dim, int act_dim,
                                const std::vector<float>& low, const std::vector<float>& high);

// Attention band K: cfg.history() for the transformer (each layer sees the last K tokens), 1 for the MLP.
int context_length(const PolicyConfig& cfg);
// Observations one output depends on: layers (K-1) + 1 for the transformer (bands stack), 1 for the MLP.
int receptive_field(const PolicyConfig& cfg);

// Wraps a payload with the header above (magic selects the kind: "FRW1" weights, "FRC1" checkpoints).
std::string frame_payload(std::string_view magic4, uint32_t arch_hash, std::string_view payload);

// Checks magic, size, checksum and (if expected_arch_hash != 0) the architecture hash; returns the payload.
// Throws std::runtime_error naming what is wrong (truncated, bad checksum, other architecture, ...).
std::string_view unframe_payload(std::string_view magic4, uint32_t expected_arch_hash, std::string_view blob);

uint32_t architecture_hash(const std::string& architecture);

}  // namespace fishrl::policy
