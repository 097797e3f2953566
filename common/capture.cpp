#include "capture.h"

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "crc32c.h"

namespace fishrl {
namespace {

void put_u32(std::string& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(char((v >> (8 * i)) & 0xff));
}
uint32_t get_u32(const char* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(uint8_t(p[i])) << (8 * i);
  return v;
}

// Upper bound on one record: anything larger is a corrupt length, not data.
constexpr uint32_t kMaxRecord = 1u << 30;

}  // namespace

CaptureWriter::CaptureWriter(const std::string& path) : path_(path) {
  uint64_t keep = 0;
  bool exists = false;
  {
    std::ifstream probe(path, std::ios::binary);
    exists = bool(probe);
  }
  if (exists) {
    CaptureReader r(path);  // throws if it is not a capture file
    capture::Record rec;
    while (r.next(&rec)) {
      ++records_;
      if (rec.has_chunk()) max_episode_id_ = std::max<uint64_t>(max_episode_id_, rec.chunk().episode_id());
      if (rec.has_summary())
        max_episode_id_ = std::max<uint64_t>(max_episode_id_, rec.summary().episode_id());
    }
    keep = r.torn_tail_offset() >= 0 ? uint64_t(r.torn_tail_offset()) : r.offset();
    if (truncate(path.c_str(), off_t(keep)) != 0)
      throw std::runtime_error("capture " + path + ": cannot cut torn tail: " + std::strerror(errno));
    f_ = std::fopen(path.c_str(), "ab");
  } else {
    f_ = std::fopen(path.c_str(), "wb");
    if (f_) std::fwrite(kCaptureMagic, 1, 8, f_);
    keep = 8;
  }
  if (!f_) throw std::runtime_error("cannot open capture file " + path + ": " + std::strerror(errno));
  bytes_ = keep;
  std::fflush(f_);
}

CaptureWriter::~CaptureWriter() {
  if (f_) {
    sync();
    std::fclose(f_);
  }
}

void CaptureWriter::append(const capture::Record& rec) {
  buf_.clear();
  const std::string payload = rec.SerializeAsString();
  std::string len;
  put_u32(len, uint32_t(payload.size()));
  buf_ += len;
  put_u32(buf_, crc32c_masked(crc32c(len)));
  buf_ += payload;
  put_u32(buf_, crc32c_masked(crc32c(payload)));
  if (std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size() || std::fflush(f_) != 0)
    throw std::runtime_error("capture " + path_ + ": write failed: " + std::strerror(errno) +
                             " (disk full?)");
  ++records_;
  bytes_ += buf_.size();
}

void CaptureWriter::sync() {
  std::fflush(f_);
  fdatasync(fileno(f_));
}

CaptureReader::CaptureReader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open capture file " + path);
  data_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (data_.size() < 8 || std::memcmp(data_.data(), kCaptureMagic, 8) != 0) {
    if (data_.size() < 8 && std::memcmp(data_.data(), kCaptureMagic, data_.size()) == 0) {
      torn_ = 0;  // crashed while writing the magic itself
      pos_ = data_.size();
      return;
    }
    throw std::runtime_error(path + " is not a fishrl capture file (no FISHREC1 header)");
  }
}

CaptureReader::~CaptureReader() = default;

bool CaptureReader::read_at(uint64_t pos, void* dst, size_t n) {
  if (pos + n > data_.size()) return false;
  std::memcpy(dst, data_.data() + pos, n);
  return true;
}

// Parses the record at pos. Returns true if valid. `torn` is set when it runs past the end of the file.
bool CaptureReader::try_record(uint64_t pos, capture::Record* rec, uint64_t* next_pos, bool* torn) {
  *torn = false;
  const uint64_t size = data_.size();
  if (pos + 8 > size) {
    *torn = true;
    return false;
  }
  const char* p = data_.data() + pos;
  const uint32_t len = get_u32(p);
  if (crc32c_masked(crc32c(p, 4)) != get_u32(p + 4) || len > kMaxRecord) return false;
  if (pos + 8 + len + 4 > size) {
    *torn = true;
    return false;
  }
  if (crc32c_masked(crc32c(p + 8, len)) != get_u32(p + 8 + len)) {
    // A bad payload CRC on the very last record is a torn write too (partial page write).
    *torn = pos + 8 + len + 4 == size;
    return false;
  }
  if (!rec->ParseFromArray(p + 8, int(len))) return false;
  *next_pos = pos + 8 + len + 4;
  return true;
}

bool CaptureReader::next(capture::Record* rec) {
  if (torn_ >= 0) return false;
  while (pos_ < data_.size()) {
    uint64_t next_pos = 0;
    bool torn = false;
    if (try_record(pos_, rec, &next_pos, &torn)) {
      pos_ = next_pos;
      return true;
    }
    if (torn) {
      torn_ = int64_t(pos_);
      return false;
    }
    // Corruption: resynchronise on the next offset where a whole valid record starts.
    const uint64_t bad = pos_;
    uint64_t scan = pos_ + 1;
    for (; scan + 8 <= data_.size(); ++scan) {
      bool t = false;
      if (try_record(scan, rec, &next_pos, &t)) break;
    }
    if (scan + 8 > data_.size()) {
      corrupt_.push_back({bad, "corrupt record; no valid record after it (" +
                                   std::to_string(data_.size() - bad) + " bytes unreadable)"});
      pos_ = data_.size();
      return false;
    }
    corrupt_.push_back({bad, "corrupt record; skipped " + std::to_string(scan - bad) + " bytes"});
    pos_ = next_pos;
    return true;
  }
  return false;
}

}  // namespace fishrl
