# fishrl-ppo-pendulum: the in-process PPO learning curve on Pendulum-v1 (issue 5's proof on a known benchmark).
# fishrl_ppo_pendulum (the loop) is also used by tests/unit/learning.
add_library(fishrl_ppo_pendulum STATIC pendulum_loop.cpp)
target_include_directories(fishrl_ppo_pendulum PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_ppo_pendulum PUBLIC fishrl_ppo fishrl_policy fishrl_env)
target_compile_options(fishrl_ppo_pendulum PRIVATE ${FISHRL_WARNINGS})

add_executable(fishrl-ppo-pendulum main.cpp)
target_link_libraries(fishrl-ppo-pendulum PRIVATE fishrl_ppo_pendulum)
target_compile_options(fishrl-ppo-pendulum PRIVATE ${FISHRL_WARNINGS})
