// The developed-flow cache: an episode that starts from a cached flow (memory or disk) is bit for bit the
// episode that spun up its own; corrupt files are replaced; other physics never shares a flow.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fish/fish_env.h"
#include "fish/spin_up_cache.h"

using namespace fishrl;
namespace fs = std::filesystem;

namespace {

FishConfig test_config() {
  FishConfig c;
  c.set_resolution(16);
  c.set_spin_up_time(0.5);
  return c;
}

struct Trace {
  std::vector<float> values;  // every observation and reward of the episode
  std::string source;
};

Trace run(const FishConfig& c) {
  fish::FishEnv env(c, 40);
  Trace t;
  t.values = env.reset(1);
  t.source = env.spin_up_source();
  for (int n = 0; n < 40; ++n) {
    const float a[4] = {0.01f * std::cos(0.4f * n), 0.f, 0.03f * std::cos(0.4f * n + 1.5708f), 0.f};
    const StepResult r = env.step(a);
    t.values.insert(t.values.end(), r.obs.begin(), r.obs.end());
    t.values.push_back(float(r.reward));
  }
  return t;
}

class SpinUpCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fishrl_spinup_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fish::set_spin_up_cache_dir(dir_.string());
    fish::forget_spin_up_memory();
  }
  void TearDown() override {
    fish::forget_spin_up_memory();
    fs::remove_all(dir_);
  }
  std::vector<fs::path> files() const {
    std::vector<fs::path> f;
    if (fs::exists(dir_))
      for (auto& e : fs::directory_iterator(dir_)) f.push_back(e.path());
    return f;
  }
  fs::path dir_;
};

}  // namespace

TEST_F(SpinUpCache, CachedEpisodesAreBitForBitTheFreshOne) {
  const Trace fresh = run(test_config());
  EXPECT_EQ(fresh.source, "computed");
  ASSERT_EQ(files().size(), 1u);
  const Trace mem = run(test_config());
  EXPECT_EQ(mem.source, "memory");
  fish::forget_spin_up_memory();
  const Trace disk = run(test_config());
  EXPECT_EQ(disk.source, "disk");
  // Bit for bit: compare the bytes, not with a tolerance.
  ASSERT_EQ(fresh.values.size(), disk.values.size());
  EXPECT_EQ(0, std::memcmp(fresh.values.data(), mem.values.data(), fresh.values.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(fresh.values.data(), disk.values.data(), fresh.values.size() * sizeof(float)));
  // And without any cache at all.
  fish::set_spin_up_cache_dir("");
  fish::forget_spin_up_memory();
  const Trace none = run(test_config());
  EXPECT_EQ(none.source, "computed");
  EXPECT_EQ(0, std::memcmp(fresh.values.data(), none.values.data(), fresh.values.size() * sizeof(float)));
}

TEST_F(SpinUpCache, CorruptFileIsReplacedAndOtherPhysicsGetsItsOwnFlow) {
  const Trace fresh = run(test_config());
  ASSERT_EQ(files().size(), 1u);
  {  // flip one byte in the middle of the fields
    std::fstream f(files()[0], std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(0, std::ios::end);
    const auto size = f.tellg();
    f.seekp(size / 2);
    char c = 0;
    f.read(&c, 1);
    f.seekp(size / 2);
    c ^= 0x5a;
    f.write(&c, 1);
  }
  fish::forget_spin_up_memory();
  const Trace again = run(test_config());
  EXPECT_EQ(again.source, "computed");
  EXPECT_EQ(0, std::memcmp(fresh.values.data(), again.values.data(), fresh.values.size() * sizeof(float)));
  fish::forget_spin_up_memory();
  EXPECT_EQ(run(test_config()).source, "disk");  // the replacement is good

  FishConfig other = test_config();
  other.set_reynolds(3000);
  EXPECT_EQ(run(other).source, "computed");
  EXPECT_EQ(files().size(), 2u);
  EXPECT_NE(fish::spin_up_key(other), fish::spin_up_key(test_config()));
  // The blend rate and the band sweeps change the developed flow too.
  FishConfig blend = test_config();
  blend.set_blend_tau(blend.blend_tau() + 0.05);
  EXPECT_NE(fish::spin_up_key(blend), fish::spin_up_key(test_config()));
  FishConfig sweeps = test_config();
  sweeps.set_poisson_band_sweeps(sweeps.poisson_band_sweeps() + 1);
  EXPECT_NE(fish::spin_up_key(sweeps), fish::spin_up_key(test_config()));
  FishConfig tol = test_config();
  tol.set_poisson_tol(tol.poisson_tol() * 2);
  EXPECT_NE(fish::spin_up_key(tol), fish::spin_up_key(test_config()));
  FishConfig plain = test_config();
  plain.set_poisson_krylov(!plain.poisson_krylov());
  EXPECT_NE(fish::spin_up_key(plain), fish::spin_up_key(test_config()));
  FishConfig integrator = test_config();
  integrator.set_blend_integrator(FishConfig::EXPONENTIAL);
  EXPECT_NE(fish::spin_up_key(integrator), fish::spin_up_key(test_config()));
  // Fields that do not change the developed flow (reward, limits, control step) share it.
  FishConfig reward_only = test_config();
  reward_only.set_alpha(0.3);
  reward_only.set_control_dt(0.02);
  EXPECT_EQ(fish::spin_up_key(reward_only), fish::spin_up_key(test_config()));
}

TEST_F(SpinUpCache, UnwritableDirectoryStillRunsTheEpisode) {
  fish::set_spin_up_cache_dir("/proc/fishrl-cannot-write-here");
  const Trace t = run(test_config());
  EXPECT_EQ(t.source, "computed");
  for (float v : t.values) EXPECT_TRUE(std::isfinite(v));
}
