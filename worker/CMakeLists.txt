# BDIM flow solver (no LibTorch): fishrl_cfd
add_subdirectory(cfd)

# The three-link fish: fishrl_fish
add_subdirectory(fish)

# Environments behind one interface: fishrl_env
add_library(fishrl_env STATIC pendulum.cpp env_factory.cpp acting_policy.cpp)
target_include_directories(fishrl_env PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_env PUBLIC fishrl_fish fishrl_common)
target_compile_options(fishrl_env PRIVATE ${FISHRL_WARNINGS})

# The worker daemon
add_library(fishrl_worker_lib STATIC worker_daemon.cpp worker_status.cpp episode_runner.cpp policy_cache.cpp
  network_policy.cpp)
target_include_directories(fishrl_worker_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_worker_lib PUBLIC fishrl_env fishrl_policy fishrl_common cppzmq)
target_compile_options(fishrl_worker_lib PRIVATE ${FISHRL_WARNINGS})

add_executable(fishrl-worker worker_main.cpp)
target_link_libraries(fishrl-worker PRIVATE fishrl_worker_lib)
target_compile_options(fishrl-worker PRIVATE ${FISHRL_WARNINGS})
