// Wire helpers: envelope encode/decode with protocol-version and sanity checks, shared by both daemons.
#pragma once
#include <cstdint>
#include <string>

#include "wire.pb.h"

namespace fishrl {

inline constexpr uint32_t kProtocolVersion = wire::PROTOCOL_VERSION;

enum class DecodeStatus {
  kOk,
  kEmpty,         // zero-length message
  kUnparseable,   // not a protobuf Envelope
  kBadVersion,    // another protocol version
  kNoBody,        // an envelope with nothing in it
  kNonFinite,     // NaN or Inf in a frame or weights header
  kInconsistent,  // fields that contradict each other (sizes, ids)
};

const char* to_string(DecodeStatus s);

// Parses bytes into `out` and checks what every receiver needs checked. `detail` says what was wrong.
DecodeStatus decode_envelope(const void* data, size_t size, wire::Envelope* out, std::string* detail);

// Stamps protocol version and the sender's next sequence number.
class EnvelopeWriter {
 public:
  std::string encode(wire::Envelope& env) {
    env.set_protocol_version(kProtocolVersion);
    env.set_sequence(++sequence_);
    return env.SerializeAsString();
  }
  uint64_t sequence() const { return sequence_; }

 private:
  uint64_t sequence_ = 0;
};

// True when every float in the chunk (obs, actions, rewards, info) is finite.
bool chunk_is_finite(const wire::FrameChunk& chunk, std::string* where);

}  // namespace fishrl
