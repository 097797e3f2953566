// Every shipped config (deploy/configs, its study/ folder) loads with its rules, and its environment can be
// built: a config whose sensors sit inside the BDIM band, whose fish touches a wall or whose grid is not a
// multiple of 8 fails here instead of on a user's cluster.
#include <gtest/gtest.h>

#include <filesystem>

#include "config_load.h"
#include "env.h"

using namespace fishrl;
namespace fs = std::filesystem;

TEST(ShippedConfigs, EveryOneLoadsAndBuildsItsEnvironment) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(std::string(FISHRL_SOURCE_DIR) + "/deploy/configs")) {
    if (e.path().extension() != ".pbtxt") continue;
    SCOPED_TRACE(e.path().string());
    RunConfig cfg;
    ASSERT_NO_THROW(cfg = load_config_file(e.path().string()));
    EXPECT_NO_THROW(make_env(cfg.env()));
    if (cfg.env().has_fish())
      for (uint32_t f : cfg.job().refine_factors()) {
        EnvConfig fine = cfg.env();
        fine.mutable_fish()->set_resolution(f * cfg.env().fish().resolution());
        EXPECT_NO_THROW(make_env(fine)) << "refinement factor " << f;
      }
    ++n;
  }
  EXPECT_GE(n, 15);
}
