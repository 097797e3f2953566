# What both sides need, without LibTorch: config loading, logging, wire helpers, capture records, the
# environment's shape, CURVE key files.
add_library(fishrl_common STATIC
  crc32c.cpp
  log.cpp
  config_load.cpp
  config_check.cpp
  env_shape.cpp
  gait_search_rules.cpp
  wire.cpp
  capture.cpp
  capture_episodes.cpp
  rate_limit.cpp
  stop_signals.cpp
  worker_network.cpp
  curve_keys.cpp
  curve_socket.cpp)
target_include_directories(fishrl_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_common PUBLIC fishrl_proto spdlog::spdlog cppzmq Threads::Threads)
target_compile_options(fishrl_common PRIVATE ${FISHRL_WARNINGS})

# The actor-critic (LibTorch), one definition for learner and worker: fishrl_policy
add_subdirectory(policy)
