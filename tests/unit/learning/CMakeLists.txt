# The learning library's tests. The PPO-on-Pendulum test needs the loop in tools/ppo_pendulum; pull that
# directory in here if tools/ did not add it.
if(NOT TARGET fishrl_ppo_pendulum)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tools/ppo_pendulum ${CMAKE_BINARY_DIR}/tools/ppo_pendulum)
endif()

# Torch-free pieces: fast to build.
fishrl_test(learning_math_test
  SOURCES test_setup.cpp gae_test.cpp running_stats_test.cpp metrics_files_test.cpp
  LIBS fishrl_ppo
  LABEL unit)

# The actor-critic, PPO update, BC and checkpoints.
fishrl_test(learning_policy_test
  SOURCES test_setup.cpp policy_test.cpp ppo_learner_test.cpp acting_logprob_test.cpp
  LIBS fishrl_ppo fishrl_policy fishrl_ppo_pendulum fishrl_env
  LABEL unit)

# PPO learns Pendulum-v1 (small budget: tells learning from chance). MLP ~20 s, transformer ~45 s on one core.
fishrl_test(learning_pendulum_test
  SOURCES test_setup.cpp pendulum_learning_test.cpp
  LIBS fishrl_ppo_pendulum
  LABEL unit)
fishrl_test(learning_pendulum_transformer_test
  SOURCES test_setup.cpp pendulum_transformer_learning_test.cpp
  LIBS fishrl_ppo_pendulum
  LABEL integration)
