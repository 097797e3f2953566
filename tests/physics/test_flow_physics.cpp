// The flow analysis of a real episode on the 16-cells-per-length test grid (deploy/configs/fish-test.pbtxt,
// 200 steps, the gait of the integration test at omega 9.42): what the wake lines and the energy split must
// satisfy whatever the resolution.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis_window.h"
#include "energy_per_link.h"
#include "episode_pass.h"
#include "episode_source.h"
#include "fish_shape.h"
#include "wake_profiles.h"

using namespace fishrl;

namespace {

struct Run {
  tools::EpisodeSource src;
  flow::EpisodeTrace trace;
  flow::AnalysisWindow window;
  std::optional<flow::WakeProfiles> wake;
};

Run& run() {
  static Run r = [] {
    Run r;
    tools::EpisodeOptions o;
    o.config = std::string(FISHRL_SOURCE_DIR) + "/deploy/configs/fish-test.pbtxt";
    o.gait = "0,0.01,0.03,0,9.42,0,0,1.5708,0";
    r.src = tools::make_episode_source(o);
    auto& env = dynamic_cast<fish::FishEnv&>(*r.src.env);
    const flow::FishShape shape(r.src.cfg.env().fish());
    r.window = flow::last_whole_period(flow::motion_period(r.src.gait, {}, env.control_dt()),
                                       r.src.cfg.env().max_steps(), env.control_dt());
    r.trace = flow::run_episode_pass(r.src, env, [&](const flow::StepRecord& s, const fish::FishEnv& e) {
      if (!r.wake) r.wake.emplace(shape, e.flow());
      if (s.step >= r.window.first_step && s.step <= r.window.last_step) r.wake->add(e.flow());
    });
    return r;
  }();
  return r;
}

}  // namespace

TEST(FlowPhysics, TheEpisodeRunsItsWholeLength) {
  EXPECT_EQ(run().trace.steps.size(), 200u);
  EXPECT_TRUE(run().trace.early_stop.empty());
  EXPECT_EQ(run().wake->samples(), 67);
}

// Between free-slip walls the volume flux through any vertical line equals the inflow's, so the line mean of
// u is U; far from the body the mean profile tends to the free stream, raised a little by the confinement:
// the wake's deficit (int (1 - u) dy ~ 0.12 over the central L*) is made up by the outer 2 L* (~ +6 %).
TEST(FlowPhysics, WakeLinesCarryTheInflowAndTendToTheFreeStreamAwayFromTheBody) {
  const auto& w = *run().wake;
  ASSERT_EQ(w.lines().size(), 3u);
  for (std::size_t l = 0; l < 3; ++l) {
    double mean = 0;
    for (std::size_t j = 0; j < w.heights().size(); ++j) mean += w.mean_u(l, j);
    mean /= double(w.heights().size());
    const auto s = w.stats(l);
    std::printf(
        "line %dL x %.4f: mean u %.7f, far u %.4f, min %.4f at %.3f, centre %.4f, flux deficit %.4f\n",
        w.lines()[l].k, s.x, mean, s.u_far, s.u_min, s.y_min, s.u_centre, s.flux_deficit);
    EXPECT_NEAR(mean, 1.0, 1e-3);
    EXPECT_NEAR(s.u_far, 1.0, 0.1);
    EXPECT_NEAR(w.mean_u(l, 0), 1.0, 0.1);                       // at the bottom wall
    EXPECT_NEAR(w.mean_u(l, w.heights().size() - 1), 1.0, 0.1);  // at the top wall
    EXPECT_LT(s.u_min, 0.9);                                     // a drag wake behind this gait (C_T < 0)
  }
}

TEST(FlowPhysics, EnergyPartsSumToTheTotalPerStepAndOverThePeriod) {
  const auto& tr = run().trace;
  for (const auto& s : tr.steps)
    for (int k = 0; k < 3; ++k) {
      const double sum = s.power.x[k] + s.power.y[k] + s.power.rot[k];
      EXPECT_NEAR(sum, s.power.total[k], 1e-12 * (1 + std::abs(s.power.total[k]))) << s.step << " " << k;
    }
  const auto e = flow::window_energy(tr, run().window);
  double all = 0, all_sub = 0;
  for (int k = 0; k < 3; ++k) {
    std::printf("link %d: W_x %.6g W_y %.6g W_rot %.6g total %.6g (sub-step integral %.6g)\n", k + 1, e.x[k],
                e.y[k], e.rot[k], e.total[k], e.total_substeps[k]);
    EXPECT_NEAR(e.x[k] + e.y[k] + e.rot[k], e.total[k], 1e-12);
    // The split is each step's mean over its CFD sub-steps (FishEnv::last_power), so its window integral is
    // the solver's own work integral. (It was sampled at the end of each step: 11 % off on link 2 at 16
    // cells.)
    EXPECT_NEAR(e.total[k], e.total_substeps[k],
                1e-7 * (std::abs(e.total_substeps[k]) + 1e-9));  // float sums
    all += e.total[k], all_sub += e.total_substeps[k];
  }
  EXPECT_NEAR(all, all_sub, 1e-7 * std::abs(all_sub));
  // The head and joint 0 do not move in this gait (A1 = A4 = 0): link 1 exchanges no energy, link 2 only by
  // rotation about its fixed joint.
  EXPECT_EQ(e.total[0], 0.0);
  EXPECT_EQ(e.y[1], 0.0);
  EXPECT_LT(e.total[2], 0.0);  // the tail works on the fluid
}
