# PPO, GAE, BC, checkpoints, metrics (LibTorch): fishrl_ppo
add_subdirectory(ppo)

# The gait search's pure parts (sampler, Pareto front, gaits.csv), without LibTorch: fast unit tests.
add_library(fishrl_gait_search STATIC
  low_discrepancy.cpp
  gait_sampler.cpp
  gait_repeats.cpp
  pareto.cpp
  gaits_csv.cpp)
target_include_directories(fishrl_gait_search PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_gait_search PUBLIC fishrl_common)
target_compile_options(fishrl_gait_search PRIVATE ${FISHRL_WARNINGS})

add_library(fishrl_learner_lib STATIC
  learner_daemon.cpp
  worker_registry.cpp
  lease_table.cpp
  message_handler.cpp
  job.cpp
  ppo_job.cpp
  bc_job.cpp
  gaits_job.cpp
  pipeline_job.cpp
  run_summary.cpp
  learner_run.cpp
  run_dir_guard.cpp
  trajectory_convert.cpp)
target_include_directories(fishrl_learner_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_learner_lib PUBLIC fishrl_gait_search fishrl_ppo fishrl_policy fishrl_env fishrl_common cppzmq)
target_compile_options(fishrl_learner_lib PRIVATE ${FISHRL_WARNINGS})

# The default config is compiled in, so `fishrl-learner` with no --config runs the main job.
file(READ ${CMAKE_SOURCE_DIR}/deploy/configs/quick.pbtxt FISHRL_DEFAULT_CONFIG)
configure_file(default_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_config.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/deploy/configs/quick.pbtxt)
add_executable(fishrl-learner learner_main.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_config.cpp)
target_include_directories(fishrl-learner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl-learner PRIVATE fishrl_learner_lib)
target_compile_options(fishrl-learner PRIVATE ${FISHRL_WARNINGS})

# The gait search as its own command: the learner daemon with job.mode forced to GAITS.
add_executable(fishrl-gaits gaits_main.cpp)
target_link_libraries(fishrl-gaits PRIVATE fishrl_learner_lib)
target_compile_options(fishrl-gaits PRIVATE ${FISHRL_WARNINGS})
