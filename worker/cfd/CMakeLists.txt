# fishrl_cfd: the 2D BDIM incompressible-flow solver (no LibTorch). See docs/cfd.md.
add_library(fishrl_cfd STATIC
  motion.cpp
  circle.cpp
  naca.cpp
  body_union.cpp
  measure.cpp
  convection_diffusion.cpp
  blend.cpp
  boundary.cpp
  multigrid.cpp
  openmp_spin.cpp
  parallel.cpp
  projection.cpp
  flow.cpp
  flow_snapshot.cpp
  forces.cpp
  sampling.cpp
  vti_writer.cpp
  png_writer.cpp
  colormap.cpp)
# Headers are included as "cfd/flow.h".
target_include_directories(fishrl_cfd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# OpenMP compiles this library's row loops only (-fopenmp stays private; consumers just link libgomp, which
# LibTorch links anyway). One thread by default: parallel.h runs a loop outside OpenMP then.
target_link_libraries(fishrl_cfd PUBLIC Threads::Threads PRIVATE PNG::PNG spdlog::spdlog OpenMP::OpenMP_CXX)
# -O3 vectorises the stencil loops. -fno-trapping-math lets GCC if-convert the selects (upwind,
# solid mask) into vector blends and -fno-math-errno inlines sqrt; neither changes a result (no
# -ffast-math, no reassociation). GCC does contract a*b+c into FMA here (C++ defaults to
# -ffp-contract=fast; x86-64-v3 has FMA): fields are bit-reproducible for one build and -march, not
# across them, and a mirrored flow matches its mirror to round-off rather than exactly (measured
# 2.9e-6 of 5.1 in F_y at 24 cells; -ffp-contract=off would make it exact at some speed). FISHRL_CFD_ARCH (default x86-64-v3: AVX2, any x86 since 2013, the CI and user
# machines) sets -march; set it to "" for a portable x86-64 build or "native" to tune further.
set(FISHRL_CFD_ARCH "x86-64-v3" CACHE STRING "-march for fishrl_cfd (empty: compiler default)")
target_compile_options(fishrl_cfd PRIVATE ${FISHRL_WARNINGS} $<$<CONFIG:Release>:-O3> -fno-trapping-math -fno-math-errno)
if(FISHRL_CFD_ARCH)
  target_compile_options(fishrl_cfd PRIVATE -march=${FISHRL_CFD_ARCH})
endif()
