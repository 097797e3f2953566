// job.gait_search in a config: ranges by field option, and the cross-field rules, with file:line:field.
#include <gtest/gtest.h>

#include "config_load.h"
#include "gait_sampler.h"

using fishrl::ConfigError;
using fishrl::parse_config_text;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_config_text(text, "g.pbtxt");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kHead = "env { fish {} }\njob {\n  mode: GAITS\n  gait_search {\n";
const std::string kFour =
    "    amplitude { min: 0 max: 0 }\n    amplitude { min: 0.01 max: 0.01 }\n"
    "    amplitude { min: 0.01 max: 0.03 points: 3 }\n    amplitude { min: 0 max: 0 }\n";
const std::string kOmega = "    omega { min: 6 max: 12 points: 2 }\n";
const std::string kTail = "  }\n}\n";

}  // namespace

TEST(GaitSearchConfig, ValidSearchLoads) {
  const auto c = parse_config_text(kHead + kFour + kOmega + kTail, "g.pbtxt");
  EXPECT_EQ(fishrl::gait_count(c.job().gait_search()), 6u);
}

TEST(GaitSearchConfig, AmplitudeAboveTheActionBoundNamesLine) {
  const std::string e = error_of(kHead + "    amplitude { min: 0 max: 0.05 points: 2 }\n" + kTail);
  EXPECT_NE(e.find("g.pbtxt:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("job.gait_search.amplitude[0].max"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed range: [0, 0.03]"), std::string::npos) << e;
}

TEST(GaitSearchConfig, MinAboveMaxNamesTheRange) {
  const std::string four =
      "    amplitude { min: 0 max: 0 }\n    amplitude { min: 0.01 max: 0.01 }\n"
      "    amplitude { min: 0.02 max: 0.01 }\n    amplitude { min: 0 max: 0 }\n";
  const std::string e = error_of(kHead + four + kOmega + kTail);
  EXPECT_NE(e.find("g.pbtxt:7:"), std::string::npos) << e;
  EXPECT_NE(e.find("job.gait_search.amplitude[2].max: max 0.01 is below min 0.02"), std::string::npos) << e;
}

TEST(GaitSearchConfig, GridPointsMustMatchFixedOrFree) {
  EXPECT_NE(error_of(kHead + kFour + "    omega { min: 6 max: 12 }\n" + kTail).find("GRID needs points >= 2"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kFour + "    omega { min: 6 max: 6 points: 3 }\n" + kTail)
                .find("min == max fixes this parameter"),
            std::string::npos);
  // A sample ignores points.
  EXPECT_EQ(error_of(kHead + kFour + "    omega { min: 6 max: 12 }\n    method: SOBOL\n" + kTail), "");
}

TEST(GaitSearchConfig, CountsAndPresence) {
  EXPECT_NE(
      error_of(kHead + "    amplitude { min: 0 max: 0 }\n" + kOmega + kTail).find("exactly 4 amplitude"),
      std::string::npos);
  EXPECT_NE(error_of(kHead + kFour + kOmega + "    phase { min: 0 max: 1 points: 2 }\n" + kTail)
                .find("4 phase ranges"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kFour + kTail).find("omega is 0 for every gait"), std::string::npos);
  EXPECT_NE(error_of("env { fish {} } job { mode: GAITS }").find("needs job.gait_search"), std::string::npos);
  EXPECT_NE(error_of("env { pendulum {} } " + std::string("job {\n  mode: GAITS\n  gait_search {\n") + kFour +
                     kOmega + kTail)
                .find("GAITS runs the fish"),
            std::string::npos);
  // A PIPELINE that runs the search first is held to the same rules; one that reuses a finished search is
  // not.
  const std::string pipeline = "env { fish {} }\njob {\n  mode: PIPELINE\n  gait_search {\n";
  EXPECT_NE(error_of(pipeline + kFour + kTail).find("omega is 0 for every gait"), std::string::npos);
  EXPECT_EQ(error_of(pipeline + kFour + kOmega + kTail), "");
  EXPECT_EQ(error_of("job { mode: PIPELINE bc_gait_run: \"runs/g\" gait_search { keep_best: 2 } }"), "");
  // Outside GAITS, a gait_search with only BC's fields is fine.
  EXPECT_EQ(error_of("job { mode: BC gait_search { keep_best: 3 rank_by: ETA } }"), "");
}

TEST(GaitSearchConfig, AFullCircleOfPhaseMayBeWrittenRound) {
  const std::string phases =
      "    phase { min: 0 max: 6.2832 }\n    phase { min: -6.2832 max: 0 }\n"
      "    phase { min: -3.1416 max: 3.1416 }\n    phase { min: 0 max: 6.283185307179586 }\n";
  EXPECT_EQ(error_of(kHead + kFour + kOmega + phases + "    method: SOBOL\n" + kTail), "");
  const std::string e = error_of(kHead + kFour + kOmega + "    phase { min: 0 max: 6.3 }\n" + kTail);
  EXPECT_NE(e.find("job.gait_search.phase[0].max"), std::string::npos) << e;
}

TEST(GaitSearchConfig, HugeGridIsRefused) {
  std::string four;
  for (int i = 0; i < 4; ++i) four += "    amplitude { min: 0 max: 0.03 points: 100 }\n";
  EXPECT_NE(error_of(kHead + four + kOmega + kTail).find("more than 1000000"), std::string::npos);
}

TEST(GaitSearchConfig, ForcedModeIsJudgedToo) {
  // fishrl-gaits forces GAITS before the checks: a config without a search fails with the file named.
  try {
    parse_config_text("env { fish {} }", "plain.pbtxt",
                      [](fishrl::RunConfig& c) { c.mutable_job()->set_mode(fishrl::JobConfig::GAITS); });
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("plain.pbtxt: field job.gait_search: job.mode GAITS needs"),
              std::string::npos)
        << e.what();
  }
}

TEST(GaitSearchConfig, TheOptimisersBudgetLambdaAndFreeParametersAreChecked) {
  const std::string sobol = "    method: SOBOL samples: 16\n" + kFour + "    omega { min: 6 max: 12 }\n";
  auto with = [&](const std::string& head, const std::string& opt) {
    return error_of(kHead + head + "    optimiser { " + opt + " }\n" + kTail);
  };
  // A3 and omega free: the default lambda is 4 + floor(3 ln 2) = 6.
  EXPECT_EQ(with(sobol, "budget: 222"), "");
  EXPECT_EQ(with(sobol, "budget: 6"), "");
  EXPECT_NE(with(sobol, "budget: 5")
                .find("job.gait_search.optimiser.budget: budget 5 is less than one generation "
                      "of 6 candidates"),
            std::string::npos)
      << with(sobol, "budget: 5");
  EXPECT_NE(with(sobol, "budget: 20 lambda: 1").find("lambda is 0 (the default"), std::string::npos);
  EXPECT_NE(with(sobol, "budget: 20 lambda: 40").find("less than one generation of 40"), std::string::npos);
  EXPECT_NE(with(sobol, "budget: 20 sigma0: 0").find("job.gait_search.optimiser.sigma0"), std::string::npos);
  EXPECT_EQ(with(sobol, "budget: 0 lambda: 1"), "");  // off: nothing to check
  // After a grid too: it gives a start and the boxes as well as a sample.
  EXPECT_EQ(with(kFour + kOmega, "budget: 12 lambda: 4"), "");
  // A grid of fixed parameters leaves the optimiser nothing to move.
  const std::string fixed =
      "    amplitude { min: 0 max: 0 }\n    amplitude { min: 0.01 max: 0.01 }\n"
      "    amplitude { min: 0.02 max: 0.02 }\n    amplitude { min: 0 max: 0 }\n    omega { min: 6 max: 6 }\n";
  EXPECT_NE(with(fixed, "budget: 12 lambda: 4").find("the optimiser needs a range with max > min"),
            std::string::npos);
  const auto c = parse_config_text(kHead + sobol + "    optimiser { budget: 24 lambda: 4 seed: 9 }\n" + kTail,
                                   "g.pbtxt");
  EXPECT_EQ(c.job().gait_search().optimiser().sigma0(), 0.2);
  EXPECT_EQ(c.job().gait_search().optimiser().seed(), 9u);
}
