# The three-link fish (issue 4): kinematics now; body, sensors, forces and the environment build on worker/cfd.
add_library(fishrl_fish STATIC kinematics.cpp)
target_include_directories(fishrl_fish PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(fishrl_fish PRIVATE ${FISHRL_WARNINGS})
