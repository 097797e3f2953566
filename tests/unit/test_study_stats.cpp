// fishrl-study-stats' arithmetic on known answers: Student's t quantiles against the table and the closed
// forms, a t-interval and a median interval worked out by hand, the paired difference of a made-up study, n =
// 1, the verdict words, and the messages for bad summary.csv files.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "study_stats.h"

using namespace fishrl::study;

namespace {

// A study from summary.csv texts: {method, seed, text}.
struct File {
  std::string method;
  int seed;
  std::string text;
};
Study study(const std::vector<File>& files) {
  std::vector<Run> runs;
  for (const auto& f : files)
    runs.push_back(parse_summary_csv(
        f.text, "OUT/" + f.method + "/seed" + std::to_string(f.seed) + "/summary.csv", f.method, f.seed));
  return make_study(runs, "OUT");
}

// The message of the StudyError that `f` throws ("" if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const StudyError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StudentT, QuantilesMatchTheTable) {
  // Two-sided 95 %: t(0.975, df) from any table, to its three decimals.
  EXPECT_NEAR(t95(1), 12.706, 1e-3);
  EXPECT_NEAR(t95(2), 4.303, 1e-3);
  EXPECT_NEAR(t95(4), 2.776, 1e-3);
  EXPECT_NEAR(t95(9), 2.262, 1e-3);
  EXPECT_NEAR(t95(29), 2.045, 1e-3);
  EXPECT_NEAR(t95(1e7), 1.959964, 1e-5);  // the normal's limit
  EXPECT_GT(t95(29), t95(30));            // falls with df, also between whole ones
  EXPECT_GT(t95(2.5), t95(3));
  EXPECT_LT(t95(2.5), t95(2));
}

TEST(StudentT, QuantilesMatchTheClosedForms) {
  // df = 1 is Cauchy: t = tan(pi (p - 1/2)). df = 2: F(t) = 1/2 + t / (2 sqrt(2 + t^2)), so with a = 2p - 1,
  // t = a sqrt(2 / (1 - a^2)).
  for (double p : {0.6, 0.9, 0.975, 0.995, 0.9995}) {
    const double cauchy = std::tan(std::numbers::pi * (p - 0.5));
    EXPECT_NEAR(student_t_quantile(p, 1), cauchy, 1e-9 * cauchy) << p;
    const double a = 2 * p - 1;
    EXPECT_NEAR(student_t_quantile(p, 2), a * std::sqrt(2 / (1 - a * a)), 1e-9) << p;
    EXPECT_NEAR(student_t_quantile(1 - p, 2), -student_t_quantile(p, 2), 1e-12) << p;  // symmetric
  }
  EXPECT_EQ(student_t_quantile(0.5, 7), 0);
  EXPECT_THROW(student_t_quantile(1, 3), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(0.975, 0), std::invalid_argument);
}

TEST(StudentT, CdfAndIncompleteBeta) {
  for (double t : {-30.0, -2.0, -0.1, 0.0, 0.5, 3.0, 100.0})
    EXPECT_NEAR(student_t_cdf(t, 1), 0.5 + std::atan(t) / std::numbers::pi, 1e-12) << t;
  EXPECT_NEAR(student_t_cdf(t95(9), 9), 0.975, 1e-12);  // the quantile inverts the cdf
  // I_x(a, 1) = x^a, I_x(1, b) = 1 - (1 - x)^b.
  EXPECT_NEAR(incomplete_beta(3, 1, 0.4), std::pow(0.4, 3), 1e-13);
  EXPECT_NEAR(incomplete_beta(1, 2.5, 0.7), 1 - std::pow(0.3, 2.5), 1e-13);
  EXPECT_EQ(incomplete_beta(2, 3, 0), 0);
  EXPECT_EQ(incomplete_beta(2, 3, 1), 1);
}

TEST(MeanInterval, ByHand) {
  // 1..5: mean 3, s^2 = (4+1+0+1+4)/4 = 2.5, s / sqrt(5) = sqrt(0.5) = 0.70711; t(0.975, 4) = 2.77645:
  // 3 -+ 1.96324.
  const std::vector<double> x = {4, 1, 5, 2, 3};
  const MeanCI m = mean_ci(x);
  EXPECT_EQ(m.n, 5u);
  EXPECT_DOUBLE_EQ(m.mean, 3);
  EXPECT_NEAR(m.sd, std::sqrt(2.5), 1e-12);
  ASSERT_TRUE(m.ci);
  EXPECT_NEAR(m.ci->lo, 3 - 1.963243, 1e-6);
  EXPECT_NEAR(m.ci->hi, 3 + 1.963243, 1e-6);
  EXPECT_EQ(verdict(m), "finding: above 0");
}

TEST(MeanInterval, OneValueHasNoIntervalAndNoneNothing) {
  const std::vector<double> one = {-4.5};
  const MeanCI m = mean_ci(one);
  EXPECT_EQ(m.n, 1u);
  EXPECT_EQ(m.mean, -4.5);
  EXPECT_FALSE(m.ci);
  EXPECT_EQ(verdict(m), "no interval at n = 1");
  const MedianCI med = median_ci(one);
  EXPECT_EQ(med.median, -4.5);
  EXPECT_FALSE(med.ci);
  EXPECT_EQ(med.coverage, 0);

  const MeanCI none = mean_ci(std::vector<double>{});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_EQ(verdict(none), "no data");
}

TEST(Verdict, FindingOnlyWhereTheIntervalExcludesZero) {
  // -2 -+ t(0.975, 2) s / sqrt(3) with s = 1: -2 -+ 2.484, spans 0; with s = 0.5: -2 -+ 1.242, below it.
  EXPECT_EQ(verdict(mean_ci(std::vector<double>{-3, -2, -1})), "indistinguishable at n = 3");
  EXPECT_EQ(verdict(mean_ci(std::vector<double>{-3, -2.5, -2})), "finding: below 0");
  EXPECT_EQ(verdict(mean_ci(std::vector<double>{1, 2})), "indistinguishable at n = 2");  // 1.5 -+ 6.35
}

TEST(MedianInterval, OrderStatisticsWithTheirCoverage) {
  EXPECT_DOUBLE_EQ(binomial_half_cdf(0, 5), 1.0 / 32);
  EXPECT_DOUBLE_EQ(binomial_half_cdf(2, 5), 0.5);
  EXPECT_EQ(binomial_half_cdf(-1, 5), 0);
  EXPECT_EQ(binomial_half_cdf(5, 5), 1);

  // n = 10: [x_(2), x_(9)] covers with 1 - 2 (1 + 10) / 1024 = 0.97852; [x_(3), x_(8)] only 1 - 2 * 56 / 1024
  // = 0.89063 < 95 %.
  std::vector<double> ten;
  for (int i = 10; i >= 1; --i) ten.push_back(i);
  MedianCI m = median_ci(ten);
  EXPECT_DOUBLE_EQ(m.median, 5.5);
  ASSERT_TRUE(m.ci);
  EXPECT_EQ(m.rank, 2u);
  EXPECT_EQ(m.ci->lo, 2);
  EXPECT_EQ(m.ci->hi, 9);
  EXPECT_NEAR(m.coverage, 1 - 22.0 / 1024, 1e-12);

  // n = 6: [min, max] covers with 1 - 2 / 64 = 0.96875. n = 5: no interval reaches 95 %, so [min, max] with
  // its 1 - 2 / 32 = 0.9375; n = 2: 0.5.
  m = median_ci(std::vector<double>{3, 1, 4, 1, 5, 9});
  EXPECT_DOUBLE_EQ(m.median, 3.5);
  EXPECT_EQ(m.ci->lo, 1);
  EXPECT_EQ(m.ci->hi, 9);
  EXPECT_DOUBLE_EQ(m.coverage, 0.96875);
  m = median_ci(std::vector<double>{5, 1, 4, 2, 3});
  EXPECT_EQ(m.median, 3);
  EXPECT_EQ(m.rank, 1u);
  EXPECT_DOUBLE_EQ(m.coverage, 0.9375);
  m = median_ci(std::vector<double>{2, -1});
  EXPECT_DOUBLE_EQ(m.median, 0.5);
  EXPECT_DOUBLE_EQ(m.coverage, 0.5);
}

TEST(Dominates, BothAtLeastAsGoodOneBetterEtaOnlyWithThrust) {
  EXPECT_TRUE(dominates(0.5, 0.2, 0.4, 0.2));
  EXPECT_TRUE(dominates(0.4, 0.3, 0.4, 0.2));
  EXPECT_FALSE(dominates(0.4, 0.2, 0.4, 0.2));   // equal
  EXPECT_FALSE(dominates(0.5, 0.1, 0.4, 0.2));   // a trade-off
  EXPECT_FALSE(dominates(-0.1, 0.9, 0.4, 0.1));  // drag: its eta counts for nothing
  EXPECT_TRUE(dominates(0.1, 0.01, -0.2, 0.5));  // thrust beats drag whatever drag's "eta"
}

TEST(Study, PairedDifferenceOfAMadeUpStudy) {
  const std::string h =
      "name,alpha,beta,ppo_ct,ppo_eta,gait_ct,gait_eta,ppo_minus_gait,fine_ppo_minus_gait\n";
  // A - B on ppo_minus_gait: seeds 1-3 give 6, 4, 5: mean 5, s = 1, 5 -+ 4.30265 / sqrt(3) = 5 -+ 2.48414.
  // Seed 4 is B's only. fine_ppo_minus_gait: A's seed 3 did not produce one, so the pair has seeds 1 and 2: 2
  // and 4, mean 3, s = sqrt(2), 3 -+ 12.7062 (indistinguishable).
  const Study s = study({{"a", 1, h + "a,1,0.05,0.5,0.2,0.4,0.2,10,1\n"},
                         {"a", 2, h + "a,1,0.05,0.3,0.2,0.4,0.2,20,6\n"},
                         {"a", 3, h + "a,1,0.05,0.5,0.1,0.4,0.2,30,\n"},
                         {"b", 1, h + "b,1,0.05,0.5,0.2,0.5,0.2,4,-1\n"},
                         {"b", 2, h + "b,1,0.05,0.5,0.2,0.5,0.2,16,2\n"},
                         {"b", 3, h + "b,1,0.05,0.5,0.2,0.5,0.2,25,0\n"},
                         {"b", 4, h + "b,1,0.05,0.5,0.2,0.5,0.2,99,0\n"}});
  EXPECT_EQ(s.methods(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(margin_columns(s), (std::vector<std::string>{"ppo_minus_gait", "fine_ppo_minus_gait"}));

  PairedDifference p = paired(by_seed(s, "a", "ppo_minus_gait"), by_seed(s, "b", "ppo_minus_gait"));
  EXPECT_EQ(p.seeds, (std::vector<int>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(p.diff.mean, 5);
  ASSERT_TRUE(p.diff.ci);
  EXPECT_NEAR(p.diff.ci->lo, 5 - 2.484138, 1e-6);
  EXPECT_NEAR(p.diff.ci->hi, 5 + 2.484138, 1e-6);
  EXPECT_EQ(p.a_above, 3u);
  EXPECT_EQ(verdict(p.diff), "finding: above 0");

  p = paired(by_seed(s, "a", "fine_ppo_minus_gait"), by_seed(s, "b", "fine_ppo_minus_gait"));
  EXPECT_EQ(p.seeds, (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(p.diff.mean, 3);
  EXPECT_NEAR(p.diff.ci->hi - 3, 12.706205, 1e-5);
  EXPECT_EQ(verdict(p.diff), "indistinguishable at n = 2");

  // The empty cell is skipped and counted.
  const ColumnSummary c = summarise(s, "a", "fine_ppo_minus_gait");
  EXPECT_EQ(c.mean.n, 2u);
  EXPECT_EQ(c.empty, 1u);
  EXPECT_EQ(c.seeds, (std::vector<int>{1, 2}));
  EXPECT_EQ(c.wins, 2u);
  EXPECT_EQ(c.min, 1);
  EXPECT_EQ(c.max, 6);

  // Domination of (ppo_ct, ppo_eta) over (gait_ct, gait_eta): a's seed 1 dominates, seed 2 is dominated,
  // seed 3 trades eta for C_T.
  const auto cols = domination_columns(s, "ppo_minus_gait");
  ASSERT_TRUE(cols);
  EXPECT_EQ((*cols)[2], "gait_ct");
  const DominationCount d = domination(s, "a", *cols);
  EXPECT_EQ(d.n, 3u);
  EXPECT_EQ(d.ppo, 1u);
  EXPECT_EQ(d.baseline, 1u);
  EXPECT_EQ(d.neither, 1u);
  EXPECT_FALSE(domination_columns(s, "fine_ppo_minus_gait"));  // no fine_* C_T, eta in this study

  const std::string md = report(s, {});
  EXPECT_NE(md.find("| a | b | 3 | 1-3 | 5 | [2.5159, 7.4841] | 3 of 3 | finding: above 0 |  |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| a | 2 | 1 | 3.5 |"), std::string::npos) << md;  // a's fine margin: n 2, 1 empty
  EXPECT_NE(md.find("| a | 3 | 1 of 3 | 1 | 1 | 0 |"), std::string::npos) << md;
  // --paired a:b on one column only.
  const std::string one = report(s, {{"fine_ppo_minus_gait"}, {{"b", "a"}}});
  EXPECT_EQ(one.find("### ppo_minus_gait"), std::string::npos);
  EXPECT_NE(one.find("| b | a | 2 | 1, 2 | -3 |"), std::string::npos) << one;
}

TEST(Study, BaselineColumnsTakeTheMarginsPrefix) {
  const Study s =
      study({{"m", 1,
              "fine_ppo_ct,fine_ppo_eta,fine_best_gait_ct,fine_best_gait_eta,opt_gait_ct,opt_gait_eta,"
              "fine_ppo_minus_best_gait,fine_ppo_minus_opt_gait\n1,1,1,1,1,1,1,1\n"}});
  EXPECT_EQ(
      domination_columns(s, "fine_ppo_minus_best_gait"),
      (std::array<std::string, 4>{"fine_ppo_ct", "fine_ppo_eta", "fine_best_gait_ct", "fine_best_gait_eta"}));
  // No fine_opt_gait_*: the unprefixed opt_gait_* then.
  EXPECT_EQ(domination_columns(s, "fine_ppo_minus_opt_gait"),
            (std::array<std::string, 4>{"fine_ppo_ct", "fine_ppo_eta", "opt_gait_ct", "opt_gait_eta"}));
}

TEST(Study, OlderFilesWithoutAColumnCountAsEmpty) {
  const Study s = study({{"m", 1, "name,ppo_minus_gait\nm,3\n"},
                         {"m", 2, "name,ppo_minus_gait,fine_ppo_minus_best_gait\nm,4,-2\n"}});
  EXPECT_EQ(s.columns, (std::vector<std::string>{"name", "ppo_minus_gait", "fine_ppo_minus_best_gait"}));
  const ColumnSummary c = summarise(s, "m", "fine_ppo_minus_best_gait");
  EXPECT_EQ(c.mean.n, 1u);
  EXPECT_EQ(c.empty, 1u);
  EXPECT_NE(report(s, {}).find("counted as empty: m/seed1."), std::string::npos);
}

TEST(Study, BadInputNamesTheFileAndTheLine) {
  const std::string f = "OUT/m/seed1/summary.csv";
  EXPECT_EQ(error_of([&] { parse_summary_csv("", f, "m", 1); }), f + ":1: empty (no header, no data row)");
  EXPECT_EQ(error_of([&] { parse_summary_csv("a,b\n", f, "m", 1); }),
            f + ":2: no data row under the header (the run wrote no result)");
  EXPECT_EQ(error_of([&] { parse_summary_csv("a,b\n1\n", f, "m", 1); }),
            f + ":2: 1 field where the header (line 1) has 2 columns");
  EXPECT_EQ(error_of([&] { parse_summary_csv("a,b\n1,2\n3,4\n", f, "m", 1); }),
            f + ":3: a second data row (a summary.csv holds one run; the first is on line 2)");
  EXPECT_EQ(error_of([&] { parse_summary_csv("a,a\n1,2\n", f, "m", 1); }),
            f + ":1: the column 'a' twice in the header");
  // CRLF and a trailing blank line are fine.
  EXPECT_EQ(parse_summary_csv("a,b\r\n1,2\r\n\r\n", f, "m", 1).cells.at("b"), "2");

  const Study s = study({{"m", 1, "name,ppo_minus_gait,fine_ppo_minus_gait\nm,abc,nan\n"}});
  EXPECT_EQ(error_of([&] { number(s.runs[0], "ppo_minus_gait"); }),
            f + ":2: column 'ppo_minus_gait': 'abc' is not a number");
  EXPECT_EQ(
      error_of([&] { number(s.runs[0], "fine_ppo_minus_gait"); }),
      f + ":2: column 'fine_ppo_minus_gait': 'nan' is not a finite number (a failed run? leave the cell "
          "empty to skip it)");
  EXPECT_EQ(error_of([&] { report(s, {}); }), f + ":2: column 'ppo_minus_gait': 'abc' is not a number");
  EXPECT_EQ(error_of([&] {
              report(s, {{"ppo_minus_opt_gait"}, {}});
            }),
            f + ":1: no column 'ppo_minus_opt_gait', nor in any other summary.csv of the study (its margin "
                "columns: ppo_minus_gait, fine_ppo_minus_gait)");
  EXPECT_EQ(error_of([&] {
              report(s, {{}, {{"m", "x"}}});
            }),
            "paired comparison m:x: the study has no method 'x' (its methods: m)");
  EXPECT_EQ(error_of([] { make_study({}, "OUT"); }),
            "OUT: an empty study (no OUT/<config>/seed<k>/summary.csv)");
}

// The windows of 10: the first, the lowest of those starting after episode 20, the last.
TEST(Study, TrainingCurveWindows) {
  std::vector<double> r(40);
  for (size_t k = 0; k < r.size(); ++k) r[k] = double(k);  // mean of episodes k..k+9 is k + 4.5
  r[25] = -1000;                                           // a dip after episode 20
  const auto c = fishrl::study::training_curve(r);
  EXPECT_EQ(c.episodes, 40u);
  EXPECT_DOUBLE_EQ(*c.first, 4.5);
  EXPECT_DOUBLE_EQ(*c.last, 34.5);
  // The lowest window after episode 20 holds the dip: episodes 21..30 (0-based 20..29), (245 - 25 - 1000)
  // / 10.
  EXPECT_DOUBLE_EQ(*c.lowest_after, (245.0 - 25.0 - 1000.0) / 10.0);
  const auto short_run = fishrl::study::training_curve(std::vector<double>(25, 1.0));
  EXPECT_TRUE(short_run.first.has_value());
  EXPECT_FALSE(short_run.lowest_after.has_value());  // no window starts after episode 20 and fits
}

TEST(Study, EpisodesCsvKeepsThePpoRowsInOrder) {
  const std::string csv =
      "episode_id,tag,steps,return\n1,gait,200,5\n2,ppo,200,1.5\n3,eval,200,9\n4,ppo,200,-2\n";
  EXPECT_EQ(fishrl::study::ppo_returns_from_episodes_csv(csv, "e.csv"), (std::vector<double>{1.5, -2}));
  try {
    fishrl::study::ppo_returns_from_episodes_csv("episode_id,tag,return\n1,ppo,x\n", "e.csv");
    FAIL() << "a return that is no number is refused";
  } catch (const fishrl::study::StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("e.csv:2: return 'x'"), std::string::npos) << e.what();
  }
}
