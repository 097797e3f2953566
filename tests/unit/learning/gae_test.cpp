// GAE against sequences computed by hand (gamma 0.9, lambda 0.8; gamma*lambda = 0.72).
#include <gtest/gtest.h>

#include "gae.h"

using fishrl::ppo::gae;
using fishrl::ppo::gae_fragment;

namespace {
const std::vector<float> r = {1, 2, 3}, v = {0.5f, 1.0f, 1.5f};
constexpr double g = 0.9, l = 0.8;

void expect_near(const std::vector<float>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-5) << "index " << i;
}
}  // namespace

TEST(Gae, TerminationDoesNotBootstrap) {
  // delta2 = 3 - 1.5 = 1.5; delta1 = 2 + 0.9*1.5 - 1 = 2.35; delta0 = 1 + 0.9*1 - 0.5 = 1.4
  // A2 = 1.5; A1 = 2.35 + 0.72*1.5 = 3.43; A0 = 1.4 + 0.72*3.43 = 3.8696
  auto out = gae_fragment(r, v, /*bootstrap=*/2.0f, /*terminated=*/true, g, l);
  expect_near(out.advantages, {3.8696, 3.43, 1.5});
  expect_near(out.returns, {3.8696 + 0.5, 3.43 + 1.0, 1.5 + 1.5});
}

TEST(Gae, TruncationAndFragmentEndBootstrap) {
  // delta2 = 3 + 0.9*2 - 1.5 = 3.3; A1 = 2.35 + 0.72*3.3 = 4.726; A0 = 1.4 + 0.72*4.726 = 4.80272
  auto out = gae_fragment(r, v, 2.0f, /*terminated=*/false, g, l);
  expect_near(out.advantages, {4.80272, 4.726, 3.3});
  expect_near(out.returns, {5.30272, 5.726, 4.8});
}

TEST(Gae, EpisodeBoundaryInsideTheSequence) {
  // Steps 0,1 are one episode, step 2 starts another. V(s'_t): 1.0, 7.0 (final obs), 2.0.
  const std::vector<float> next = {1.0f, 7.0f, 2.0f};
  {  // terminated at step 1: delta1 = 2 - 1 = 1, A1 = 1 (nothing flows across), A0 = 1.4 + 0.72 = 2.12; A2
     // = 3.3
    const bool term[] = {false, true, false}, ended[] = {false, true, true};
    auto out = gae(r, v, next, term, ended, g, l);
    expect_near(out.advantages, {2.12, 1.0, 3.3});
  }
  {  // truncated at step 1: delta1 = 2 + 0.9*7 - 1 = 7.3, A1 = 7.3, A0 = 1.4 + 0.72*7.3 = 6.656; A2 = 3.3
    const bool term[] = {false, false, false}, ended[] = {false, true, true};
    auto out = gae(r, v, next, term, ended, g, l);
    expect_near(out.advantages, {6.656, 7.3, 3.3});
  }
}

TEST(Gae, LambdaOneGivesDiscountedReturnMinusValue) {
  // lambda = 1: A_t = sum_k gamma^k r_{t+k} + gamma^{T-t} V_boot - V_t
  auto out = gae_fragment(r, v, 2.0f, false, 0.9, 1.0);
  const double ret2 = 3 + 0.9 * 2, ret1 = 2 + 0.9 * ret2, ret0 = 1 + 0.9 * ret1;
  expect_near(out.returns, {ret0, ret1, ret2});
}

TEST(Gae, RejectsMismatchedLengths) {
  const std::vector<float> short_v = {1};
  EXPECT_THROW(gae_fragment(r, short_v, 0, false, g, l), std::invalid_argument);
}
