# BDIM solver tests. Label unit: fast checks of stencils, bodies, allocation, determinism and
# robustness. Label physics: validations against known answers (they print their figures).
fishrl_test(cfd_unit_tests
  SOURCES test_kernel_stencil.cpp test_bodies.cpp test_flow_unit.cpp
  LIBS fishrl_cfd
  LABEL unit)
fishrl_test(cfd_physics_tests
  SOURCES test_validation.cpp
  LIBS fishrl_validate_cases fishrl_cfd
  LABEL physics)
fishrl_test(test_fish_symmetry
  SOURCES test_fish_symmetry.cpp
  LIBS fishrl_fish fishrl_env
  LABEL physics)
