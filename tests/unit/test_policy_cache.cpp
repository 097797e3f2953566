// The worker's weights cache: a blob whose checksum fails is never stored, so it can never act.
#include <gtest/gtest.h>

#include "crc32c.h"
#include "policy_cache.h"

using namespace fishrl;

static wire::Weights weights(uint64_t v, const std::string& blob) {
  wire::Weights w;
  w.set_version(v);
  w.set_blob(blob);
  w.set_crc32c(crc32c(blob));
  return w;
}

TEST(PolicyCache, RejectsCorruptBlobs) {
  PolicyCache c(2);
  std::string why;
  auto w = weights(3, std::string(1000, 'a'));
  w.mutable_blob()->at(500) = 'b';  // one flipped byte in transit
  EXPECT_FALSE(c.put(w, &why));
  EXPECT_NE(why.find("checksum"), std::string::npos);
  EXPECT_EQ(c.get(3), nullptr);
  EXPECT_FALSE(c.put(weights(0, "x"), &why));  // version 0 means "no network"
}

TEST(PolicyCache, KeepsTheNewestVersions) {
  PolicyCache c(2);
  for (uint64_t v = 1; v <= 4; ++v) ASSERT_TRUE(c.put(weights(v, "blob" + std::to_string(v)), nullptr));
  EXPECT_EQ(c.get(1), nullptr);
  EXPECT_EQ(c.get(2), nullptr);
  ASSERT_NE(c.get(4), nullptr);
  EXPECT_EQ(c.get(4)->blob(), "blob4");
  EXPECT_EQ(c.newest(), 4u);
}

// An evaluation of an older checkpoint fetches its (older) version after newer ones: it must stay until used.
TEST(PolicyCache, AnOlderVersionFetchedLastIsKept) {
  PolicyCache c(2);
  ASSERT_TRUE(c.put(weights(30, "new"), nullptr));
  ASSERT_TRUE(c.put(weights(31, "newer"), nullptr));
  ASSERT_TRUE(c.put(weights(21, "old checkpoint"), nullptr));
  ASSERT_NE(c.get(21), nullptr);
  EXPECT_EQ(c.get(21)->blob(), "old checkpoint");
  EXPECT_EQ(c.get(30), nullptr);  // the least recently stored went
  ASSERT_NE(c.get(31), nullptr);
  EXPECT_EQ(c.newest(), 31u);
}
