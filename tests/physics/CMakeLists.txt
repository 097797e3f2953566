# Physics tests: validations against known answers (they print their figures) and the fish's physics on
# real grids.
fishrl_test(cfd_physics_tests
  SOURCES test_validation.cpp
  LIBS fishrl_validate_cases fishrl_cfd
  LABEL physics)
fishrl_test(test_fish_symmetry
  SOURCES test_fish_symmetry.cpp
  LIBS fishrl_fish fishrl_env
  LABEL physics)
fishrl_test(test_fish_env SOURCES test_fish_env.cpp LIBS fishrl_fish fishrl_env LABEL physics)
fishrl_test(test_fish_spin_up SOURCES test_fish_spin_up.cpp LIBS fishrl_fish LABEL physics)
fishrl_test(test_fish_thrust SOURCES test_fish_thrust.cpp LIBS fishrl_fish fishrl_env LABEL physics)
# Flow analysis (tools/flow, docs/flow-analysis.md) of a real 16-cells-per-length episode: mass flux through
# the wake lines, energy bookkeeping.
fishrl_test(test_flow_physics SOURCES test_flow_physics.cpp LIBS fishrl_flow_analysis LABEL physics)
