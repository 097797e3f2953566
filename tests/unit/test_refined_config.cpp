// The refinement check's config: the grid and any floor on the sub-steps refine together.
#include <gtest/gtest.h>

#include "refined_config.h"

using namespace fishrl;

TEST(RefinedConfig, MultipliesTheResolutionAndKeepsTheRest) {
  RunConfig cfg;
  cfg.set_name("r");
  cfg.mutable_env()->mutable_fish()->set_resolution(48);
  cfg.mutable_env()->mutable_fish()->set_cfl(0.6);
  const RunConfig fine = refined_config(cfg, 2);
  EXPECT_EQ(fine.env().fish().resolution(), 96u);
  EXPECT_EQ(fine.env().fish().cfl(), 0.6);  // the CFL limit halves dt with h by itself
  EXPECT_FALSE(fine.env().fish().has_min_substeps()) << "an unset floor stays unset";
  EXPECT_EQ(fine.name(), "r");
}

TEST(RefinedConfig, AFloorOnTheSubStepsRefinesWithTheGridUpToItsMaximum) {
  RunConfig cfg;
  cfg.mutable_env()->mutable_fish()->set_resolution(48);
  cfg.mutable_env()->mutable_fish()->set_min_substeps(8);
  EXPECT_EQ(refined_config(cfg, 2).env().fish().min_substeps(), 16u);
  EXPECT_EQ(refined_config(cfg, 4).env().fish().min_substeps(), 32u);
  EXPECT_EQ(refined_config(cfg, 10).env().fish().min_substeps(), 64u);  // the proto's maximum
  cfg.mutable_env()->mutable_fish()->set_min_substeps(1);
  EXPECT_EQ(refined_config(cfg, 2).env().fish().min_substeps(), 1u) << "1: the CFL limit alone, at any grid";
}
