# Whole-process tests on loopback, 2 cores: real learner, real workers, signals.
add_test(NAME integration.pendulum_kill_restart
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pendulum_kill_restart.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.pendulum_kill_restart PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL ON)

fishrl_test(test_bad_input SOURCES test_bad_input.cpp LIBS fishrl_common cppzmq LABEL integration)
add_test(NAME integration.ppo_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ppo_resume.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.ppo_resume PROPERTIES LABELS integration TIMEOUT 400 RUN_SERIAL ON)
add_test(NAME integration.pipeline
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.pipeline PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL ON)
