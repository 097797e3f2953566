// TensorBoard event files written directly (no TensorFlow): TFRecord framing around protobuf Events.
//   record = u64 length (LE) | u32 masked_crc32c(length bytes) | Event bytes | u32 masked_crc32c(Event bytes)
// File: DIR/events.out.tfevents.<unix seconds>.<hostname>; first record Event{wall_time, file_version}.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace fishrl::ppo {

class TensorboardWriter {
 public:
  explicit TensorboardWriter(const std::string& dir);  // creates dir; throws std::runtime_error
  ~TensorboardWriter();
  TensorboardWriter(const TensorboardWriter&) = delete;
  TensorboardWriter& operator=(const TensorboardWriter&) = delete;

  void scalar(const std::string& tag, double value, int64_t step);
  void scalars(const std::vector<std::pair<std::string, double>>& values, int64_t step);  // one Event
  void flush();
  const std::string& path() const { return path_; }

 private:
  void write_record(const std::string& data);
  std::string path_;
  std::FILE* f_ = nullptr;
};

// The framing alone, for tests and readers: returns the records' payloads, throws on a bad CRC or length.
std::vector<std::string> read_tfrecords(const std::string& path);

}  // namespace fishrl::ppo
