#include "weights_blob.h"

#include <cstring>
#include <sstream>
#include <stdexcept>

#include "crc32c.h"

namespace fishrl::policy {
namespace {

constexpr size_t kHeader = 4 + 4 + 8 + 4;

template <class T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // x86-64 and aarch64 are little endian; the format says so
  s.append(b, sizeof(T));
}

template <class T>
T get(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace

int context_length(const PolicyConfig& cfg) {
  return cfg.arch() == PolicyConfig::TRANSFORMER ? int(cfg.history()) : 1;
}

int receptive_field(const PolicyConfig& cfg) {
  return cfg.arch() == PolicyConfig::TRANSFORMER ? int(cfg.layers()) * (int(cfg.history()) - 1) + 1 : 1;
}

std::string architecture_string(const PolicyConfig& cfg, int obs_dim, int act_dim,
                                const std::vector<float>& low, const std::vector<float>& high) {
  std::ostringstream s;
  s.precision(9);
  if (cfg.arch() == PolicyConfig::TRANSFORMER)
    s << "banded-transformer K=" << cfg.history() << " d_model=" << cfg.d_model() << " heads=" << cfg.heads()
      << " layers=" << cfg.layers() << " ff=" << cfg.feedforward();
  else
    s << "mlp hidden=" << cfg.hidden() << " layers=" << cfg.mlp_layers();
  s << " shared=" << (cfg.shared_trunk() ? 1 : 0) << " squash=" << PolicyConfig::Squash_Name(cfg.squash())
    << " obs_clip=" << cfg.obs_clip() << " obs=" << obs_dim << " act=" << act_dim << " low=[";
  for (size_t i = 0; i < low.size(); ++i) s << (i ? "," : "") << low[i];
  s << "] high=[";
  for (size_t i = 0; i < high.size(); ++i) s << (i ? "," : "") << high[i];
  s << "]";
  return s.str();
}

uint32_t architecture_hash(const std::string& architecture) {
  const uint32_t h = crc32c(architecture);
  return h == 0 ? 1 : h;  // 0 means "do not check"
}

std::string frame_payload(std::string_view magic4, uint32_t arch_hash, std::string_view payload) {
  if (magic4.size() != 4) throw std::invalid_argument("frame_payload: magic must be 4 bytes");
  std::string out;
  out.reserve(kHeader + payload.size());
  out.append(magic4);
  put<uint32_t>(out, arch_hash);
  put<uint64_t>(out, payload.size());
  put<uint32_t>(out, crc32c(payload.data(), payload.size()));
  out.append(payload);
  return out;
}

std::string_view unframe_payload(std::string_view magic4, uint32_t expected_arch_hash,
                                 std::string_view blob) {
  if (blob.size() < kHeader)
    throw std::runtime_error("weights blob too short: " + std::to_string(blob.size()) +
                             " bytes, header needs " + std::to_string(kHeader));
  if (blob.substr(0, 4) != magic4)
    throw std::runtime_error("not a " + std::string(magic4) + " blob (bad magic '" +
                             std::string(blob.substr(0, 4)) + "')");
  const auto arch = get<uint32_t>(blob.data() + 4);
  const auto size = get<uint64_t>(blob.data() + 8);
  const auto crc = get<uint32_t>(blob.data() + 16);
  if (size != blob.size() - kHeader)
    throw std::runtime_error("blob truncated or padded: header says " + std::to_string(size) +
                             " payload bytes, have " + std::to_string(blob.size() - kHeader));
  std::string_view payload = blob.substr(kHeader);
  if (crc32c(payload.data(), payload.size()) != crc)
    throw std::runtime_error("blob checksum mismatch (corrupted)");
  if (expected_arch_hash != 0 && arch != expected_arch_hash)
    throw std::runtime_error("blob was made for another policy architecture (hash " + std::to_string(arch) +
                             ", expected " + std::to_string(expected_arch_hash) + ")");
  return payload;
}

}  // namespace fishrl::policy
