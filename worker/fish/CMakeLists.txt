# The fish's shape without the solver: geometry, kinematics, wall clearance and the config checks (the learner
# checks a fish config at startup with these alone).
add_library(fishrl_fish_shape STATIC kinematics.cpp fish_geometry.cpp wall_clearance.cpp fish_config_check.cpp)
target_include_directories(fishrl_fish_shape PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fishrl_fish_shape PUBLIC fishrl_common)
target_compile_options(fishrl_fish_shape PRIVATE ${FISHRL_WARNINGS})

# The three-link fish: the BDIM body, the reward and the environment.
add_library(fishrl_fish STATIC fish_body.cpp fish_env.cpp reward.cpp spin_up_cache.cpp period.cpp)
target_include_directories(fishrl_fish PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_fish PUBLIC fishrl_fish_shape fishrl_cfd fishrl_common)
target_include_directories(fishrl_fish PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(fishrl_fish PRIVATE ${FISHRL_WARNINGS})
