// Capture files (RUN_DIR/capture.fishrec): length-delimited protobuf records, each with a CRC-32C.
//
// Layout: "FISHREC1" then records of [u32 length][u32 masked crc32c(length)][payload][u32 masked
// crc32c(payload)], little-endian (TFRecord's framing with 32-bit lengths). A crash mid-write leaves a torn
// tail, which readers report and skip; a bad CRC with data after it is corruption, reported with its byte
// offset, and the reader resynchronises on the next valid record.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "capture.pb.h"

namespace fishrl {

inline constexpr char kCaptureMagic[9] = "FISHREC1";

class CaptureWriter {
 public:
  // Creates the file, or opens an existing one for append after cutting off a torn tail (resume).
  // Throws std::runtime_error naming the path if it cannot.
  explicit CaptureWriter(const std::string& path);
  ~CaptureWriter();
  CaptureWriter(const CaptureWriter&) = delete;
  CaptureWriter& operator=(const CaptureWriter&) = delete;

  // Appends one record and flushes it to the OS, so a crash of this process loses at most this record.
  void append(const capture::Record& rec);
  // Forces the data to disk (fdatasync); called at checkpoints and on shutdown.
  void sync();
  uint64_t records() const { return records_; }
  // Largest episode id in the file when it was opened (0 for a new file): a resumed learner numbers on from
  // it.
  uint64_t max_episode_id() const { return max_episode_id_; }
  uint64_t bytes() const { return bytes_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  FILE* f_ = nullptr;
  std::string buf_;
  uint64_t records_ = 0, bytes_ = 0, max_episode_id_ = 0;
};

struct CaptureProblem {
  uint64_t offset;
  std::string what;
};

class CaptureReader {
 public:
  // Throws std::runtime_error if the file cannot be opened or is not a capture file.
  explicit CaptureReader(const std::string& path);
  ~CaptureReader();
  CaptureReader(const CaptureReader&) = delete;
  CaptureReader& operator=(const CaptureReader&) = delete;

  // Next good record; false at the end of the file (or its torn tail).
  bool next(capture::Record* rec);
  // Offset where a torn (incomplete) last record starts, or -1 if the file ends cleanly.
  int64_t torn_tail_offset() const { return torn_; }
  // Corrupt regions found so far (inside the file, not the tail).
  const std::vector<CaptureProblem>& corruptions() const { return corrupt_; }
  uint64_t offset() const { return pos_; }

 private:
  bool read_at(uint64_t pos, void* dst, size_t n);
  bool try_record(uint64_t pos, capture::Record* rec, uint64_t* next_pos, bool* torn);
  std::vector<char> data_;  // the whole file: captures are read sequentially and fit in memory per pass
  uint64_t pos_ = 8;
  int64_t torn_ = -1;
  std::vector<CaptureProblem> corrupt_;
};

}  // namespace fishrl
