# PPO, GAE, BC, checkpoints, metrics (LibTorch): fishrl_ppo
add_subdirectory(ppo)

# CMA-ES (Hansen's tutorial) on Eigen: the equal-budget search over the trig family.
add_library(fishrl_cmaes STATIC cmaes.cpp)
target_include_directories(fishrl_cmaes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_cmaes PUBLIC Eigen3::Eigen)
target_compile_options(fishrl_cmaes PRIVATE ${FISHRL_WARNINGS})

# The gait search's pure parts (sampler, Pareto front, gaits.csv, the optimiser's bookkeeping), without
# LibTorch: fast unit tests.
add_library(fishrl_gait_search STATIC
  low_discrepancy.cpp
  gait_sampler.cpp
  gait_repeats.cpp
  pareto.cpp
  gaits_csv.cpp
  gait_optimiser.cpp)
target_include_directories(fishrl_gait_search PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_gait_search PUBLIC fishrl_common fishrl_cmaes)
target_compile_options(fishrl_gait_search PRIVATE ${FISHRL_WARNINGS})

# The learner's service without LibTorch: the daemon (socket, worker registry, lease table, message
# handler), the run directory's rules, and what needs no training: the rollout and gait-search jobs, the
# episode specs and seed streams, the pipeline summary, the evaluation report.
add_library(fishrl_service STATIC
  learner_daemon.cpp
  episode_tables.cpp
  learner_run.cpp
  worker_registry.cpp
  lease_table.cpp
  message_handler.cpp
  run_dir_guard.cpp
  episode_specs.cpp
  env_compare.cpp
  rollout_job.cpp
  gaits_job.cpp
  gait_rescore.cpp
  run_summary.cpp
  refined_config.cpp
  eval_report.cpp
  curve_auth.cpp
  status_file.cpp)
target_include_directories(fishrl_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_service PUBLIC fishrl_gait_search fishrl_fish_shape fishrl_common cppzmq
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(fishrl_service PRIVATE ${FISHRL_WARNINGS})

# The jobs that train (PPO, BC, evaluations, the pipeline) and the job a mode names: LibTorch through
# fishrl_ppo; the environment's shape from the config (common/env_shape.h), so no solver and no fish.
add_library(fishrl_learner_lib STATIC
  job_factory.cpp
  learner_options.cpp
  wire_weights.cpp
  trajectory_convert.cpp
  ppo_job.cpp
  eval_job.cpp
  eval_sequence.cpp
  bc_job.cpp
  pipeline_job.cpp)
target_include_directories(fishrl_learner_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_learner_lib PUBLIC fishrl_service fishrl_ppo fishrl_policy fishrl_common)
target_compile_options(fishrl_learner_lib PRIVATE ${FISHRL_WARNINGS})

# The default config is compiled in, so `fishrl-learner` with no --config runs the main job.
file(READ ${CMAKE_SOURCE_DIR}/deploy/configs/quick.pbtxt FISHRL_DEFAULT_CONFIG)
configure_file(default_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_config.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/deploy/configs/quick.pbtxt)
add_executable(fishrl-learner learner_main.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_config.cpp)
target_include_directories(fishrl-learner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl-learner PRIVATE fishrl_learner_lib)
target_compile_options(fishrl-learner PRIVATE ${FISHRL_WARNINGS})

# The gait search as its own command: the learner daemon with job.mode forced to GAITS (no LibTorch).
add_executable(fishrl-gaits gaits_main.cpp)
target_link_libraries(fishrl-gaits PRIVATE fishrl_service)
target_compile_options(fishrl-gaits PRIVATE ${FISHRL_WARNINGS})
