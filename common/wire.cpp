#include "wire.h"

#include <cmath>

namespace fishrl {

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kEmpty:
      return "empty message";
    case DecodeStatus::kUnparseable:
      return "unparseable protobuf";
    case DecodeStatus::kBadVersion:
      return "wrong protocol version";
    case DecodeStatus::kNoBody:
      return "envelope without body";
    case DecodeStatus::kNonFinite:
      return "non-finite values";
    case DecodeStatus::kInconsistent:
      return "inconsistent fields";
  }
  return "?";
}

namespace {
template <class R>
bool all_finite(const R& values) {
  for (float v : values)
    if (!std::isfinite(v)) return false;
  return true;
}
}  // namespace

bool chunk_is_finite(const wire::FrameChunk& chunk, std::string* where) {
  for (const auto& f : chunk.frames()) {
    auto bad = [&](const char* what) {
      if (where) *where = "frame step " + std::to_string(f.step()) + " " + what;
      return false;
    };
    if (!all_finite(f.obs())) return bad("obs");
    if (!all_finite(f.action())) return bad("action");
    if (!all_finite(f.raw_action())) return bad("raw_action");
    if (!all_finite(f.next_obs())) return bad("next_obs");
    if (!std::isfinite(f.reward()) || !std::isfinite(f.log_prob()) || !std::isfinite(f.value()))
      return bad("reward/log_prob/value");
    for (auto& [k, v] : f.reward_terms())
      if (!std::isfinite(v)) return bad("reward term");
    for (auto& [k, v] : f.info())
      if (!std::isfinite(v)) return bad("info");
  }
  return true;
}

DecodeStatus decode_envelope(const void* data, size_t size, wire::Envelope* out, std::string* detail) {
  if (size == 0) return DecodeStatus::kEmpty;
  if (size > size_t(INT32_MAX) || !out->ParseFromArray(data, int(size))) return DecodeStatus::kUnparseable;
  if (out->protocol_version() != kProtocolVersion) {
    if (detail)
      *detail = "peer speaks protocol " + std::to_string(out->protocol_version()) + ", this build " +
                std::to_string(kProtocolVersion) + "; run the same fishrl version on both sides";
    return DecodeStatus::kBadVersion;
  }
  if (out->body_case() == wire::Envelope::BODY_NOT_SET) return DecodeStatus::kNoBody;
  if (out->has_chunk()) {
    std::string where;
    if (!chunk_is_finite(out->chunk(), &where)) {
      if (detail) *detail = where;
      return DecodeStatus::kNonFinite;
    }
    if (out->chunk().frames_size() == 0) {
      if (detail) *detail = "chunk without frames";
      return DecodeStatus::kInconsistent;
    }
  }
  if (out->has_summary() && !std::isfinite(out->summary().episode_return())) {
    if (detail) *detail = "summary return";
    return DecodeStatus::kNonFinite;
  }
  return DecodeStatus::kOk;
}

}  // namespace fishrl
