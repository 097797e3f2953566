// env_shape (common) against the environments themselves: the learner sizes its policy from the config, the
// worker acts in the env it builds, and a policy of the wrong shape would not load on the worker. Checked for
// the pendulum, both fish observation sets and every shipped config.
#include <gtest/gtest.h>

#include <filesystem>

#include "config_load.h"
#include "env.h"
#include "env_shape.h"

using namespace fishrl;
namespace fs = std::filesystem;

namespace {

void expect_same_shape(const EnvConfig& cfg) {
  const EnvShape s = env_shape(cfg);
  const auto env = make_env(cfg);
  EXPECT_EQ(s.obs_dim, env->obs_dim());
  EXPECT_EQ(s.act_dim, env->act_dim());
  EXPECT_EQ(s.low, env->action_low());
  EXPECT_EQ(s.high, env->action_high());
}

}  // namespace

TEST(EnvShape, PendulumMatchesTheEnv) {
  EnvConfig cfg;
  cfg.mutable_pendulum();
  expect_same_shape(cfg);
}

TEST(EnvShape, FishWithAndWithoutSensorsMatchesTheEnv) {
  for (bool sensors : {true, false}) {
    SCOPED_TRACE(sensors ? "pressure sensors" : "no sensors");
    EnvConfig cfg;  // the defaults of config.proto
    cfg.mutable_fish()->set_pressure_sensors(sensors);
    expect_same_shape(cfg);
  }
}

TEST(EnvShape, EveryShippedConfigMatchesItsEnv) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(std::string(FISHRL_SOURCE_DIR) + "/deploy/configs")) {
    if (e.path().extension() != ".pbtxt") continue;
    SCOPED_TRACE(e.path().string());
    expect_same_shape(load_config_file(e.path().string()).env());
    ++n;
  }
  EXPECT_GE(n, 15);
}

TEST(EnvShape, NoEnvironmentIsRefusedAsMakeEnvRefusesIt) {
  EXPECT_THROW(env_shape(EnvConfig{}), std::invalid_argument);
  EXPECT_THROW(make_env(EnvConfig{}), std::invalid_argument);
}
