# BDIM solver unit tests: fast checks of stencils, bodies, allocation, determinism and robustness.
fishrl_test(cfd_unit_tests
  SOURCES test_kernel_stencil.cpp test_bodies.cpp test_flow_unit.cpp
  LIBS fishrl_cfd
  LABEL unit)
