# PPO, GAE, BC, checkpoints, metrics (LibTorch): fishrl_ppo
add_subdirectory(ppo)

add_library(fishrl_learner_lib STATIC
  learner_daemon.cpp
  worker_registry.cpp
  lease_table.cpp
  message_handler.cpp
  job.cpp)
target_include_directories(fishrl_learner_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_learner_lib PUBLIC fishrl_ppo fishrl_policy fishrl_common cppzmq)
target_compile_options(fishrl_learner_lib PRIVATE ${FISHRL_WARNINGS})

add_executable(fishrl-learner learner_main.cpp)
target_link_libraries(fishrl-learner PRIVATE fishrl_learner_lib)
target_compile_options(fishrl-learner PRIVATE ${FISHRL_WARNINGS})
