// Config loading: errors name file:line:field and the allowed range; unknown fields are errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config_load.h"

using fishrl::ConfigError;
using fishrl::parse_config_text;

static std::string error_of(const std::string& text) {
  try {
    parse_config_text(text, "cfg.pbtxt");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreValid) {
  auto c = parse_config_text("", "empty.pbtxt");
  EXPECT_EQ(c.network().heartbeat_interval_ms(), 1000u);
  EXPECT_EQ(c.env().max_steps(), 200u);
}

TEST(Config, OutOfRangeNamesLineFieldAndRange) {
  const std::string e = error_of("name: \"x\"\nnetwork {\n  heartbeat_interval_ms: 5\n}\n");
  EXPECT_NE(e.find("cfg.pbtxt:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("network.heartbeat_interval_ms"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed range: [10, 60000]"), std::string::npos) << e;
}

TEST(Config, UnknownFieldIsAnErrorWithLine) {
  const std::string e = error_of("network {\n  heartbeat_intervl_ms: 100\n}\n");
  EXPECT_NE(e.find("cfg.pbtxt:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("heartbeat_intervl_ms"), std::string::npos) << e;
}

TEST(Config, SyntaxErrorNamesLine) {
  const std::string e = error_of("seed: 3\nnetwork { bind: \n");
  EXPECT_NE(e.find("cfg.pbtxt:"), std::string::npos) << e;
}

TEST(Config, NonFiniteRejected) {
  const std::string e = error_of("ppo { gamma: nan }\n");
  EXPECT_NE(e.find("ppo.gamma"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
}

TEST(Config, ExclusiveMinimum) {
  const std::string e = error_of("ppo {\n learning_rate: 0\n}\n");
  EXPECT_NE(e.find("cfg.pbtxt:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed range: (0, 1]"), std::string::npos) << e;
}

TEST(Config, CrossFieldRules) {
  EXPECT_NE(error_of("network { reconnect_min_ms: 5000 reconnect_max_ms: 100 }").find("reconnect_min_ms"),
            std::string::npos);
  EXPECT_NE(error_of("network { bind: \"localhost:5\" }").find("not a ZeroMQ endpoint"), std::string::npos);
  EXPECT_NE(error_of("policy { arch: TRANSFORMER d_model: 30 heads: 4 }").find("multiple of policy.heads"),
            std::string::npos);
}

TEST(Config, EveryErrorIsListed) {
  const std::string e = error_of("network { heartbeat_interval_ms: 1 heartbeat_liveness: 1 }");
  EXPECT_NE(e.find("heartbeat_interval_ms"), std::string::npos);
  EXPECT_NE(e.find("heartbeat_liveness"), std::string::npos);
}

TEST(Config, MissingFile) { EXPECT_THROW(fishrl::load_config_file("/nonexistent/x.pbtxt"), ConfigError); }

TEST(Config, ResolvedTextRoundTripsWithDefaults) {
  auto c = parse_config_text("seed: 9\nenv { pendulum {} }", "a");
  const std::string text = fishrl::config_to_text(c);
  EXPECT_NE(text.find("heartbeat_interval_ms: 1000"), std::string::npos);
  auto d = parse_config_text(text, "b");
  EXPECT_EQ(d.seed(), 9u);
  EXPECT_EQ(fishrl::config_hash(c), fishrl::config_hash(d));
}

// A resume on another port (run-local.sh picks a free one) is the same run; a changed seed is not.
TEST(Config, HashIgnoresWhereTheRunListensButNotWhatItComputes) {
  auto a =
      parse_config_text("seed: 9\nenv { pendulum {} }\nnetwork { bind: \"tcp://127.0.0.1:20178\" }", "a");
  auto b =
      parse_config_text("seed: 9\nenv { pendulum {} }\nnetwork { bind: \"tcp://127.0.0.1:25208\" }", "b");
  auto c =
      parse_config_text("seed: 10\nenv { pendulum {} }\nnetwork { bind: \"tcp://127.0.0.1:20178\" }", "c");
  EXPECT_EQ(fishrl::config_hash(a), fishrl::config_hash(b));
  EXPECT_NE(fishrl::config_hash(a), fishrl::config_hash(c));
}

// A run dir's config.pbtxt loads back meaning what was given: a gait or gait search that was not given stays
// absent (the pipeline and ROLLOUT ask has_gait()), one that was given comes back with its defaults.
TEST(Config, ResolvedTextKeepsAbsentPresenceMessagesAbsent) {
  auto none = parse_config_text("env { fish {} }\njob { mode: PPO }", "a");
  auto back = parse_config_text(fishrl::config_to_text(none), "b");
  EXPECT_FALSE(back.job().has_gait());
  EXPECT_FALSE(back.job().has_gait_search());
  EXPECT_TRUE(back.has_ppo());  // ordinary sub-messages are written out with their defaults
  auto given = parse_config_text(
      "env { fish {} }\njob { mode: ROLLOUT gait { amplitude: [0, 0.01, 0.02, 0] omega: 6.28 } }", "c");
  auto back2 = parse_config_text(fishrl::config_to_text(given), "d");
  EXPECT_TRUE(back2.job().has_gait());
  EXPECT_DOUBLE_EQ(back2.job().gait().omega(), 6.28);
  // The text with defaults is the same for a message as given and as loaded back from the saved text.
  EXPECT_EQ(fishrl::text_with_defaults(none.policy()), fishrl::text_with_defaults(back.policy()));
  EXPECT_NE(none.policy().SerializeAsString(), back.policy().SerializeAsString());
}

// Every shipped config loads and builds its environment: tests/unit/test_shipped_configs.cpp.
