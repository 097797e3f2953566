#include "spin_up_cache.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>

#include "crc32c.h"
#include "fish_body.h"
#include "fish_geometry.h"

namespace fishrl::fish {
namespace {

constexpr char kMagic[8] = {'F', 'I', 'S', 'H', 'F', 'L', 'O', '1'};

std::mutex g_mutex;
std::optional<std::string> g_dir;
std::map<std::string, cfd::Flow::Snapshot> g_memory;

uint64_t fnv1a(std::string_view s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

struct Writer {
  std::string buf;
  template <class T>
  void put(const T& v) {
    buf.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put_floats(const std::vector<float>& v) {
    put(uint64_t(v.size()));
    buf.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
  }
};

struct Reader {
  std::string_view buf;
  size_t at = 0;
  template <class T>
  bool get(T& v) {
    if (buf.size() - at < sizeof(T)) return false;
    std::memcpy(&v, buf.data() + at, sizeof(T));
    at += sizeof(T);
    return true;
  }
  bool get_floats(std::vector<float>& v) {
    uint64_t n = 0;
    if (!get(n) || n > (buf.size() - at) / sizeof(float)) return false;
    v.resize(n);
    std::memcpy(v.data(), buf.data() + at, n * sizeof(float));
    at += n * sizeof(float);
    return true;
  }
};

std::string encode(const std::string& key, const cfd::Flow::Snapshot& s) {
  Writer w;
  w.buf.append(kMagic, sizeof kMagic);
  w.put(uint32_t(key.size()));
  w.buf += key;
  w.put(int32_t(s.nx)), w.put(int32_t(s.ny)), w.put(s.t), w.put(s.dt_cfl_g);
  w.put_floats(s.u), w.put_floats(s.v), w.put_floats(s.p);
  w.put(crc32c(w.buf.data(), w.buf.size()));
  return w.buf;
}

// Empty string if the file is good, else what is wrong with it.
std::string decode(std::string_view data, const std::string& key, cfd::Flow::Snapshot& s) {
  if (data.size() < sizeof kMagic + 4 || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    return "not a fishrl flow cache file";
  uint32_t crc = 0;
  std::memcpy(&crc, data.data() + data.size() - 4, 4);
  if (crc != crc32c(data.data(), data.size() - 4)) return "checksum mismatch (torn or corrupt)";
  Reader r{data.substr(0, data.size() - 4), sizeof kMagic};
  uint32_t klen = 0;
  if (!r.get(klen) || klen > r.buf.size() - r.at) return "truncated key";
  if (r.buf.substr(r.at, klen) != key) return "key mismatch (hash collision or a different solver)";
  r.at += klen;
  int32_t nx = 0, ny = 0;
  if (!r.get(nx) || !r.get(ny) || !r.get(s.t) || !r.get(s.dt_cfl_g) || !r.get_floats(s.u) ||
      !r.get_floats(s.v) || !r.get_floats(s.p))
    return "truncated fields";
  s.nx = nx, s.ny = ny;
  return "";
}

}  // namespace

void set_spin_up_cache_dir(const std::string& dir) {
  std::lock_guard lock(g_mutex);
  g_dir = dir;
}

void forget_spin_up_memory() {
  std::lock_guard lock(g_mutex);
  g_memory.clear();
}

std::string spin_up_cache_dir() {
  std::lock_guard lock(g_mutex);
  if (g_dir) return *g_dir;
  if (const char* d = std::getenv("FISHRL_CACHE_DIR")) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::string(d) + "/fishrl";
  if (const char* d = std::getenv("HOME"); d && *d) return std::string(d) + "/.cache/fishrl";
  return "";
}

uint64_t solver_fingerprint() {
  static const uint64_t fp = [] {
    // A fish moving every degree of freedom on a 64 x 32 grid for a few control steps touches the
    // measure, convection, diffusion, projection and load code: any change of theirs changes these bits.
    FishBody fish(fish_geometry({0.75, 0.5}), 0.12);
    cfd::FlowParams fp;
    fp.nx = 64, fp.ny = 32, fp.cells_per_length = 32, fp.nu = 1.0 / 6000, fp.integrate_loads = true;
    cfd::Flow flow(fp, fish.body());
    State q;
    Rates r;
    r.omega_rad = {0.5, -1.0, 2.0};
    r.ydot_links = 0.3;
    for (int n = 0; n < 4; ++n) {
      fish.set(flow.time(), q, r);
      flow.remeasure();
      flow.advance_to(flow.time() + 0.02);
      for (int i = 0; i < 3; ++i) q.theta_rad[i] += r.omega_rad[i] * 0.02;
      q.y_links += r.ydot_links * 0.02;
    }
    const auto s = flow.snapshot();
    uint32_t c = crc32c(s.u.data(), s.u.size() * 4);
    c = crc32c(s.v.data(), s.v.size() * 4, c);
    c = crc32c(s.p.data(), s.p.size() * 4, c);
    const double load = flow.load_integrals()[2].power + flow.load_integrals()[1].force().x;
    return (uint64_t(c) << 32) ^ fnv1a(std::string_view(reinterpret_cast<const char*>(&load), sizeof load));
  }();
  return fp;
}

std::string spin_up_key(const FishConfig& c) {
  // Every field the developed flow depends on (blend_tau and the band sweeps were missing until session 12,
  // the solve's tolerance and form are in since 13, the blend integrator since 15: a flow developed with one
  // blend rate was handed to a config with another).
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "resolution=%u reynolds=%.17g domain_length=%.17g domain_width=%.17g joint0_x=%.17g "
                "spin_up_time=%.17g thickness=%.17g cfl=%.17g eps=%.17g velocity_limit=%.17g blend_tau=%.17g "
                "band_sweeps=%u poisson_tol=%.17g krylov=%d blend_integrator=%d solver=%016llx",
                c.resolution(), c.reynolds(), c.domain_length(), c.domain_width(), c.joint0_x(),
                c.spin_up_time(), c.thickness(), c.cfl(), c.eps(), c.velocity_limit(), c.blend_tau(),
                c.poisson_band_sweeps(), c.poisson_tol(), int(c.poisson_krylov()), int(c.blend_integrator()),
                static_cast<unsigned long long>(solver_fingerprint()));
  return buf;
}

SpinUpResult developed_flow(const FishConfig& cfg, const std::function<cfd::Flow::Snapshot()>& spin_up) {
  const std::string key = spin_up_key(cfg);
  {
    std::lock_guard lock(g_mutex);
    if (auto it = g_memory.find(key); it != g_memory.end()) return {it->second, SpinUpResult::Source::Memory};
  }
  namespace fs = std::filesystem;
  const std::string dir = spin_up_cache_dir();
  char name[64];
  std::snprintf(name, sizeof name, "spinup-%016llx.fishflow", static_cast<unsigned long long>(fnv1a(key)));
  const fs::path file = dir.empty() ? fs::path() : fs::path(dir) / name;
  SpinUpResult out{{}, SpinUpResult::Source::Disk};
  bool have = false;
  if (!dir.empty() && fs::exists(file)) {
    std::ifstream in(file, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string why = decode(data, key, out.snapshot);
    if (why.empty())
      have = true;
    else
      spdlog::warn("spin-up cache {}: {}; computing the developed flow again", file.string(), why);
  }
  if (!have) {
    out.source = SpinUpResult::Source::Computed;
    out.snapshot = spin_up();
    if (!dir.empty()) {
      std::error_code ec;
      fs::create_directories(dir, ec);
      const fs::path tmp = file.string() + ".tmp." + std::to_string(::getpid());
      if (!ec) {
        std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
        const std::string data = encode(key, out.snapshot);
        o.write(data.data(), std::streamsize(data.size()));
        if (!o) ec = std::make_error_code(std::errc::io_error);
      }
      if (!ec) fs::rename(tmp, file, ec);
      if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        spdlog::warn(
            "spin-up cache: cannot write {} ({}); set FISHRL_CACHE_DIR or --cache-dir to a "
            "writable directory, episodes still run",
            file.string(), ec.message());
      } else {
        spdlog::info("spin-up cache: stored the developed flow for {} in {}", key, file.string());
      }
    }
  }
  std::lock_guard lock(g_mutex);
  g_memory[key] = out.snapshot;
  return out;
}

}  // namespace fishrl::fish
