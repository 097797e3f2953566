# The three-link fish: geometry, kinematics, the BDIM body, the reward and the environment.
add_library(fishrl_fish STATIC kinematics.cpp fish_geometry.cpp fish_body.cpp fish_env.cpp reward.cpp
                               spin_up_cache.cpp period.cpp wall_clearance.cpp)
target_include_directories(fishrl_fish PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_fish PUBLIC fishrl_cfd fishrl_common)
target_include_directories(fishrl_fish PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(fishrl_fish PRIVATE ${FISHRL_WARNINGS})
