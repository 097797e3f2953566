// Wire envelopes: round trips, protocol version, non-finite data and garbage are recognised.
#include <gtest/gtest.h>

#include <cmath>

#include "crc32c.h"
#include "wire.h"

using namespace fishrl;

TEST(Crc32c, KnownVector) {
  EXPECT_EQ(crc32c("123456789"), 0xE3069283u);
  EXPECT_EQ(crc32c("", 0), 0u);
  // Slicing path and byte path agree: same data in one call or split.
  std::string s(1000, 'x');
  for (size_t i = 0; i < s.size(); ++i) s[i] = char(i * 7);
  uint32_t whole = crc32c(s);
  uint32_t split = crc32c(s.data() + 3, s.size() - 3, crc32c(s.data(), 3));
  EXPECT_EQ(whole, split);
}

static wire::Envelope chunk_env() {
  wire::Envelope e;
  auto* c = e.mutable_chunk();
  c->set_lease_id(4);
  c->set_episode_id(9);
  c->set_attempt(2);
  for (int i = 0; i < 3; ++i) {
    auto* f = c->add_frames();
    f->set_step(i);
    for (int k = 0; k < 20; ++k) f->add_obs(0.5f * k + i);
    f->add_action(0.1f);
    f->set_reward(-1.5f);
    (*f->mutable_info())["ct"] = 0.25f;
  }
  return e;
}

TEST(Wire, RoundTrip) {
  EnvelopeWriter w;
  auto e = chunk_env();
  const std::string bytes = w.encode(e);
  wire::Envelope d;
  std::string detail;
  ASSERT_EQ(decode_envelope(bytes.data(), bytes.size(), &d, &detail), DecodeStatus::kOk) << detail;
  EXPECT_EQ(d.sequence(), 1u);
  EXPECT_EQ(d.chunk().frames_size(), 3);
  EXPECT_EQ(d.chunk().frames(2).obs(19), 0.5f * 19 + 2);
  EXPECT_EQ(d.chunk().frames(1).info().at("ct"), 0.25f);
  EXPECT_EQ(w.encode(e).size(), bytes.size());
  EXPECT_EQ(w.sequence(), 2u);
}

TEST(Wire, WrongVersionRejected) {
  auto e = chunk_env();
  e.set_protocol_version(kProtocolVersion + 1);
  const std::string bytes = e.SerializeAsString();
  wire::Envelope d;
  std::string detail;
  EXPECT_EQ(decode_envelope(bytes.data(), bytes.size(), &d, &detail), DecodeStatus::kBadVersion);
  EXPECT_NE(detail.find("protocol"), std::string::npos);
}

TEST(Wire, NonFiniteRejected) {
  for (float bad : {NAN, INFINITY, -INFINITY}) {
    auto e = chunk_env();
    e.mutable_chunk()->mutable_frames(1)->set_obs(5, bad);
    EnvelopeWriter w;
    const std::string bytes = w.encode(e);
    wire::Envelope d;
    std::string detail;
    EXPECT_EQ(decode_envelope(bytes.data(), bytes.size(), &d, &detail), DecodeStatus::kNonFinite);
    EXPECT_NE(detail.find("step 1"), std::string::npos) << detail;
  }
  auto e = chunk_env();
  (*e.mutable_chunk()->mutable_frames(0)->mutable_info())["p"] = NAN;
  EnvelopeWriter w;
  const std::string bytes = w.encode(e);
  wire::Envelope d;
  EXPECT_EQ(decode_envelope(bytes.data(), bytes.size(), &d, nullptr), DecodeStatus::kNonFinite);
}

TEST(Wire, GarbageTruncatedEmpty) {
  EnvelopeWriter w;
  auto e = chunk_env();
  const std::string bytes = w.encode(e);
  wire::Envelope d;
  EXPECT_EQ(decode_envelope(bytes.data(), 0, &d, nullptr), DecodeStatus::kEmpty);
  // Every strict prefix either fails to parse or parses to something the checks reject or accept safely;
  // it must never crash, and a prefix cut inside a field must not decode as OK with the full data.
  int ok = 0;
  for (size_t n = 1; n < bytes.size(); ++n) {
    wire::Envelope p;
    if (decode_envelope(bytes.data(), n, &p, nullptr) == DecodeStatus::kOk) ++ok;
  }
  EXPECT_LT(ok, int(bytes.size()) / 2);
  wire::Envelope none;
  none.set_protocol_version(kProtocolVersion);
  const std::string nb = none.SerializeAsString() + std::string("\x08\x01", 2);
  EXPECT_EQ(decode_envelope(nb.data(), nb.size(), &d, nullptr), DecodeStatus::kNoBody);
}
