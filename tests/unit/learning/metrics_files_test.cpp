// TensorBoard event files (framing checked with an independent bitwise CRC-32C) and progress.csv.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "progress_csv.h"
#include "tensorboard.pb.h"
#include "tensorboard_writer.h"

namespace fs = std::filesystem;

namespace {

uint32_t crc32c_bitwise(const unsigned char* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0x82F63B78u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}
uint32_t masked(uint32_t c) { return ((c >> 15) | (c << 17)) + 0xa282ead8u; }

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("fishrl_learning_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Crc32cReference, KnownAnswer) {
  const char* s = "123456789";
  EXPECT_EQ(crc32c_bitwise(reinterpret_cast<const unsigned char*>(s), 9), 0xE3069283u);
}

TEST(TensorboardWriter, WritesTfRecordsOfEvents) {
  auto dir = temp_dir("tb");
  std::string path;
  {
    fishrl::ppo::TensorboardWriter w(dir.string());
    path = w.path();
    w.scalar("charts/episodic_return", -1234.5, 2048);
    w.scalars({{"losses/approx_kl", 0.01}, {"losses/clipfrac", 0.125}}, 4096);
  }
  EXPECT_EQ(fs::path(path).filename().string().rfind("events.out.tfevents.", 0), 0u);

  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::vector<fishrl::tensorboard::Event> events;
  size_t pos = 0;
  while (pos < bytes.size()) {
    ASSERT_GE(bytes.size() - pos, 12u);
    uint64_t len;
    uint32_t len_crc, data_crc;
    std::memcpy(&len, bytes.data() + pos, 8);
    std::memcpy(&len_crc, bytes.data() + pos + 8, 4);
    EXPECT_EQ(len_crc, masked(crc32c_bitwise(reinterpret_cast<const unsigned char*>(bytes.data() + pos), 8)));
    ASSERT_GE(bytes.size() - pos - 12, len + 4);
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + pos + 12);
    std::memcpy(&data_crc, bytes.data() + pos + 12 + len, 4);
    EXPECT_EQ(data_crc, masked(crc32c_bitwise(data, len)));
    fishrl::tensorboard::Event ev;
    ASSERT_TRUE(ev.ParseFromArray(data, int(len)));
    events.push_back(ev);
    pos += 12 + len + 4;
  }
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].file_version(), "brain.Event:2");
  EXPECT_GT(events[0].wall_time(), 1.6e9);
  EXPECT_EQ(events[1].step(), 2048);
  ASSERT_EQ(events[1].summary().value_size(), 1);
  EXPECT_EQ(events[1].summary().value(0).tag(), "charts/episodic_return");
  EXPECT_FLOAT_EQ(events[1].summary().value(0).simple_value(), -1234.5f);
  EXPECT_EQ(events[2].step(), 4096);
  ASSERT_EQ(events[2].summary().value_size(), 2);
  EXPECT_EQ(events[2].summary().value(1).tag(), "losses/clipfrac");
  EXPECT_FLOAT_EQ(events[2].summary().value(1).simple_value(), 0.125f);
  EXPECT_EQ(fishrl::ppo::read_tfrecords(path).size(), 3u);
  fs::remove_all(dir);
}

TEST(ProgressCsv, HeaderFromFirstRowAndKeptOnAppend) {
  auto dir = temp_dir("csv");
  const auto path = (dir / "progress.csv").string();
  {
    fishrl::ppo::ProgressCsv csv(path);
    csv.row({{"global_step", 2048}, {"charts/episodic_return", -1200.5}});
    csv.row({{"charts/episodic_return", -900}, {"global_step", 4096}, {"extra", 1}});
  }
  {
    fishrl::ppo::ProgressCsv csv(path);  // a resumed run appends under the same header
    EXPECT_EQ(csv.columns().size(), 2u);
    csv.row({{"global_step", 6144}});
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "global_step,charts/episodic_return\n2048,-1200.5\n4096,-900\n6144,\n");
  fs::remove_all(dir);
}
