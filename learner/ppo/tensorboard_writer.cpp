#include "tensorboard_writer.h"

#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "crc32c.h"
#include "tensorboard.pb.h"

namespace fishrl::ppo {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

TensorboardWriter::TensorboardWriter(const std::string& dir) {
  std::filesystem::create_directories(dir);
  char host[256] = "localhost";
  gethostname(host, sizeof host - 1);
  path_ = (std::filesystem::path(dir) /
           ("events.out.tfevents." + std::to_string(int64_t(now_s())) + "." + std::string(host)))
              .string();
  f_ = std::fopen(path_.c_str(), "ab");
  if (!f_) throw std::runtime_error("cannot open TensorBoard file " + path_ + ": " + std::strerror(errno));
  tensorboard::Event ev;
  ev.set_wall_time(now_s());
  ev.set_file_version("brain.Event:2");
  write_record(ev.SerializeAsString());
  flush();
}

TensorboardWriter::~TensorboardWriter() {
  if (f_) std::fclose(f_);
}

void TensorboardWriter::write_record(const std::string& data) {
  char head[12];
  const uint64_t len = data.size();
  std::memcpy(head, &len, 8);
  const uint32_t len_crc = crc32c_masked(crc32c(head, 8));
  std::memcpy(head + 8, &len_crc, 4);
  const uint32_t data_crc = crc32c_masked(crc32c(data.data(), data.size()));
  if (std::fwrite(head, 1, 12, f_) != 12 || std::fwrite(data.data(), 1, data.size(), f_) != data.size() ||
      std::fwrite(&data_crc, 1, 4, f_) != 4)
    throw std::runtime_error("write failed: " + path_);
}

void TensorboardWriter::scalar(const std::string& tag, double value, int64_t step) {
  scalars({{tag, value}}, step);
}

void TensorboardWriter::scalars(const std::vector<std::pair<std::string, double>>& values, int64_t step) {
  tensorboard::Event ev;
  ev.set_wall_time(now_s());
  ev.set_step(step);
  auto* s = ev.mutable_summary();
  for (auto& [tag, v] : values) {
    auto* val = s->add_value();
    val->set_tag(tag);
    val->set_simple_value(float(v));
  }
  write_record(ev.SerializeAsString());
}

void TensorboardWriter::flush() { std::fflush(f_); }

std::vector<std::string> read_tfrecords(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<std::string> out;
  char head[12];
  while (in.read(head, 12)) {
    uint64_t len;
    uint32_t len_crc;
    std::memcpy(&len, head, 8);
    std::memcpy(&len_crc, head + 8, 4);
    if (crc32c_masked(crc32c(head, 8)) != len_crc) throw std::runtime_error("tfrecord: bad length crc");
    std::string data(len, '\0');
    uint32_t data_crc;
    if (!in.read(data.data(), std::streamsize(len)) || !in.read(reinterpret_cast<char*>(&data_crc), 4))
      throw std::runtime_error("tfrecord: truncated record");
    if (crc32c_masked(crc32c(data.data(), data.size())) != data_crc)
      throw std::runtime_error("tfrecord: bad data crc");
    out.push_back(std::move(data));
  }
  return out;
}

}  // namespace fishrl::ppo
