# fishrl-bench NAME: every bench_*.cpp here registers one benchmark (see bench.h).
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(fishrl-bench main.cpp machine_probe.cpp ${BENCH_SOURCES})
target_include_directories(fishrl-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
file(GLOB BENCH_LIBS_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/libs_*.cmake)
foreach(f ${BENCH_LIBS_FILES})
  include(${f})
endforeach()
# OpenMP for machine_probe.cpp (the solver's own runtime, so its fork and join cost what the solver's do).
target_link_libraries(fishrl-bench PRIVATE ${FISHRL_BENCH_LIBS} fishrl_common OpenMP::OpenMP_CXX)
target_compile_options(fishrl-bench PRIVATE ${FISHRL_WARNINGS})
