// The learner refuses, at startup and without a solver, a fish config the workers' environment would refuse:
// each with the field named.
#include <gtest/gtest.h>

#include "config_load.h"
#include "learner_run.h"

using namespace fishrl;

namespace {

std::string refusal(const std::string& fish) {
  const RunConfig cfg = parse_config_text("env { fish { " + fish + " } max_steps: 10 }", "test.pbtxt");
  try {
    check_env_config(cfg);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(EnvConfigCheck, BadFishConfigsAreConfigErrorsNamingTheField) {
  EXPECT_EQ(refusal("resolution: 32"), "");
  EXPECT_NE(refusal("resolution: 20").find("multiple of 8"), std::string::npos);  // 6 L* x 20 = 120 cells
  EXPECT_NE(refusal("resolution: 32 joint0_x: 5.9").find("env.fish.joint0_x"), std::string::npos);
  EXPECT_NE(refusal("resolution: 32 domain_width: 0.5").find("env.fish.wall_clearance"), std::string::npos);
  EXPECT_NE(refusal("resolution: 8 sensor_offset: 0.1").find("env.fish.sensor_offset"), std::string::npos);
}

TEST(EnvConfigCheck, PendulumNeedsNoChecks) {
  EXPECT_NO_THROW(check_env_config(parse_config_text("env { pendulum {} max_steps: 10 }", "p.pbtxt")));
}

}  // namespace
