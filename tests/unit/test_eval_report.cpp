// The JSON an evaluation prints, as a JSON reader sees it: every field, strings with quotes, backslashes and
// newlines intact, null where there is nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "eval_report.h"

using namespace fishrl;

namespace {

wire::EpisodeSummary summary(uint64_t id, double ret, const std::string& early_stop) {
  wire::EpisodeSummary s;
  s.set_episode_id(id);
  s.set_episode_return(ret);
  s.set_steps(200);
  s.set_early_stop(early_stop);
  (*s.mutable_metrics())["ct"] = 0.25;
  return s;
}

}  // namespace

TEST(EvalReport, EveryFieldParsesWithStringsIntact) {
  EvalReport r;
  r.checkpoint = "runs/\"odd\" dir\\ckpt_000000002.fishckpt";
  r.weights_version = 3;
  r.results = {summary(7, 10.5, ""), summary(8, 11.5, "flow: \"velocity\"\nlimit")};
  r.abandoned = {{9, "worker error: ENV_FAILURE \"bad\"\nsecond line"}};
  r.failed = "evaluation failed: 1 of 3 episodes abandoned (last: \"bad\")";
  const std::string text = eval_report_json(r);
  EXPECT_EQ(text.find('\n'), std::string::npos) << "one line";
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["checkpoint"], r.checkpoint);
  EXPECT_EQ(j["weights_version"], 3);
  EXPECT_EQ(j["episodes"], 2);
  EXPECT_DOUBLE_EQ(j["mean_return"].get<double>(), 11.0);
  ASSERT_EQ(j["results"].size(), 2u);
  EXPECT_EQ(j["results"][0]["episode_id"], 7);
  EXPECT_DOUBLE_EQ(j["results"][0]["return"].get<double>(), 10.5);
  EXPECT_EQ(j["results"][0]["steps"], 200);
  EXPECT_TRUE(j["results"][0]["early_stop"].is_null());
  EXPECT_DOUBLE_EQ(j["results"][0]["ct"].get<double>(), 0.25);
  EXPECT_EQ(j["results"][1]["early_stop"], "flow: \"velocity\"\nlimit");
  ASSERT_EQ(j["abandoned"].size(), 1u);
  EXPECT_EQ(j["abandoned"][0]["episode_id"], 9);
  EXPECT_EQ(j["abandoned"][0]["reason"], r.abandoned[0].second);
  EXPECT_EQ(j["failed"], r.failed);
  // The members in the order they have always been written.
  EXPECT_EQ(text.rfind("{\"checkpoint\":", 0), 0u) << text;
}

TEST(EvalReport, NothingRanNothingFailed) {
  const auto j = nlohmann::json::parse(eval_report_json({"ck", 1, {}, {}, ""}));
  EXPECT_EQ(j["episodes"], 0);
  EXPECT_DOUBLE_EQ(j["mean_return"].get<double>(), 0.0);
  EXPECT_TRUE(j["results"].is_array() && j["results"].empty());
  EXPECT_TRUE(j["abandoned"].is_array() && j["abandoned"].empty());
  EXPECT_TRUE(j["failed"].is_null());
}
