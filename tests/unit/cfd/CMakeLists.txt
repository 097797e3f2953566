# BDIM solver unit tests: fast checks of stencils, bodies, allocation, determinism (also across thread
# counts) and robustness. OpenMP: test_flow_threads.cpp runs the solver's row loops (parallel.h) itself.
fishrl_test(cfd_unit_tests
  SOURCES test_kernel_stencil.cpp test_bodies.cpp test_flow_unit.cpp test_flow_threads.cpp test_wall_shear.cpp
  LIBS fishrl_cfd OpenMP::OpenMP_CXX
  LABEL unit)
