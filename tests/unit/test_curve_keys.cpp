// CURVE key files: what fishrl-keys writes loads back; bad files are refused with the file and line named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "curve_keys.h"

namespace fs = std::filesystem;
using namespace fishrl;

namespace {

struct CurveKeys : ::testing::Test {
  fs::path dir;
  void SetUp() override {
    char t[] = "/tmp/fishrl-keys.XXXXXX";
    ASSERT_NE(mkdtemp(t), nullptr);
    dir = t;
  }
  void TearDown() override { fs::remove_all(dir); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }
  std::string error_of(auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(CurveKeys, WrittenPairLoadsBackAndItsPubFileIsAnAllowedKeysLine) {
  const CurveKeyPair p = generate_curve_key_pair();
  EXPECT_TRUE(is_z85_key(p.public_z85));
  write_curve_key_files(dir.string(), "worker-a", p);
  EXPECT_EQ(fs::status(dir / "worker-a.key").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  const CurveKeyPair q = load_curve_key_pair((dir / "worker-a.key").string());
  EXPECT_EQ(q.public_z85, p.public_z85);
  EXPECT_EQ(q.secret_z85, p.secret_z85);
  EXPECT_EQ(load_curve_public_key((dir / "worker-a.pub").string()), p.public_z85);
  EXPECT_EQ(load_curve_public_key((dir / "worker-a.key").string()), p.public_z85);
  const auto allowed = load_allowed_curve_keys((dir / "worker-a.pub").string());
  ASSERT_EQ(allowed.size(), 1u);
  EXPECT_EQ(allowed.at(p.public_z85), "worker-a");
  EXPECT_NE(error_of([&] { write_curve_key_files(dir.string(), "worker-a", p); }).find("not overwritten"),
            std::string::npos);
}

TEST_F(CurveKeys, SecretReadableByOthersIsRefused) {
  write_curve_key_files(dir.string(), "w", generate_curve_key_pair());
  fs::permissions(dir / "w.key", fs::perms::group_read | fs::perms::others_read, fs::perm_options::add);
  EXPECT_NE(error_of([&] { load_curve_key_pair((dir / "w.key").string()); }).find("chmod 600"), std::string::npos);
}

TEST_F(CurveKeys, PublicKeyThatIsNotTheSecretsIsRefused) {
  const CurveKeyPair a = generate_curve_key_pair(), b = generate_curve_key_pair();
  write("mixed.key", "public-key = " + a.public_z85 + "\nsecret-key = " + b.secret_z85 + "\n");
  fs::permissions(dir / "mixed.key", fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  EXPECT_NE(error_of([&] { load_curve_key_pair((dir / "mixed.key").string()); }).find("does not belong"),
            std::string::npos);
  write("only.pub", "w " + a.public_z85 + "\n");
  fs::permissions(dir / "only.pub", fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  EXPECT_NE(error_of([&] { load_curve_key_pair((dir / "only.pub").string()); }).find("expected"), std::string::npos);
}

TEST_F(CurveKeys, AllowedKeysFileWithCommentsKeysWithHashAndBadLines) {
  // Z85 has '#' in its alphabet: only whole-line comments.
  const std::string with_hash = "0000000000000000000000000000000000000#00";
  ASSERT_TRUE(is_z85_key(with_hash));
  const CurveKeyPair a = generate_curve_key_pair();
  write("allowed", "# lab workers\n\nnode1 " + a.public_z85 + "\nnode2 " + with_hash + "\n");
  const auto allowed = load_allowed_curve_keys((dir / "allowed").string());
  EXPECT_EQ(allowed.size(), 2u);
  EXPECT_EQ(allowed.at(with_hash), "node2");
  write("bad", "node1 " + a.public_z85 + "\nnode2 notakey\n");
  EXPECT_NE(error_of([&] { load_allowed_curve_keys((dir / "bad").string()); }).find("bad:2:"), std::string::npos);
  write("twice", "node1 " + a.public_z85 + "\nnode9 " + a.public_z85 + "\n");
  EXPECT_NE(error_of([&] { load_allowed_curve_keys((dir / "twice").string()); }).find("listed before as 'node1'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_allowed_curve_keys((dir / "missing").string()); }).find("cannot be read"),
            std::string::npos);
}

}  // namespace
