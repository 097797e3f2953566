# PPO, GAE, BC, checkpoints, metrics (LibTorch inside; the jobs include only torch-free headers:
# ppo_learner.h, trajectory.h, update_stats.h, gae.h, running_stats.h, checkpoint.h, tensorboard_writer.h,
# progress_csv.h). The pieces that use no LibTorch come first.
add_library(fishrl_ppo STATIC
  gae.cpp
  running_stats.cpp
  update_stats.cpp
  tensorboard_writer.cpp
  progress_csv.cpp
  ppo_update.cpp
  bc.cpp
  checkpoint.cpp
  ppo_learner.cpp)
target_include_directories(fishrl_ppo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_ppo PUBLIC fishrl_policy fishrl_common fishrl_proto spdlog::spdlog)
target_compile_options(fishrl_ppo PRIVATE ${FISHRL_WARNINGS})
