# What a local fish episode is run with (config, resolution, trig gait or trained policy), shared by
# fishrl-episode and fishrl-flow; plus the small helpers both need (number lists, step schedules, snapshots).
# LibTorch comes in through the worker's network-policy adapter and the learner's checkpoint loader.
add_library(fishrl_episode_source STATIC
  episode_source.cpp
  action_file.cpp
  policy_file.cpp
  number_list.cpp
  step_schedule.cpp
  dominant_period.cpp
  snapshot_files.cpp
  output_dir.cpp)
target_include_directories(fishrl_episode_source PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_episode_source PUBLIC fishrl_worker_lib fishrl_learner_lib fishrl_env fishrl_common)
target_compile_options(fishrl_episode_source PRIVATE ${FISHRL_WARNINGS})

add_executable(fishrl-episode main.cpp)
target_link_libraries(fishrl-episode PRIVATE fishrl_episode_source nlohmann_json::nlohmann_json)
target_compile_options(fishrl-episode PRIVATE ${FISHRL_WARNINGS})
