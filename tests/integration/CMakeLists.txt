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
# One fish episode on the 16-cells-per-length grid, run by the tool a user would run.
add_test(NAME integration.fish_episode
         COMMAND ${CMAKE_BINARY_DIR}/bin/fishrl-episode --config ${CMAKE_SOURCE_DIR}/deploy/configs/fish-test.pbtxt
                 --gait 0,0.01,0.03,0,12.566,0,0,1.5708,0)
set_tests_properties(integration.fish_episode PROPERTIES LABELS integration TIMEOUT 120
  PASS_REGULAR_EXPRESSION "\"ct\":[-0-9.e]+,\"cl\":[-0-9.e]+,\"cp\":[-0-9.e]+,\"eta\":[-0-9.e]+,\"st\":[-0-9.e]+,\"return\":[-0-9.e]+,\"steps\":200,\"early_stop\":null")
# A fish gait beyond the hard limits: every episode stops early with its reason; the worker keeps serving.
add_test(NAME integration.fish_early_stop
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fish_early_stop.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.fish_early_stop PROPERTIES LABELS integration TIMEOUT 200 RUN_SERIAL ON)
# The gait search through 2 workers: learner SIGKILLed midway and restarted; every gait once, then BC on the best.
add_test(NAME integration.gaits_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gaits_resume.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.gaits_resume PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL ON)
# The whole research pipeline (gait search -> BC -> PPO -> evaluations -> summary and figures), tiny budgets.
add_test(NAME integration.quick_pipeline
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/quick_pipeline.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.quick_pipeline PROPERTIES LABELS integration TIMEOUT 400 RUN_SERIAL ON)
# The pipeline SIGKILLed during PPO and resumed: search and BC kept, PPO continues, summary written.
add_test(NAME integration.pipeline_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_resume.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.pipeline_resume PROPERTIES LABELS integration TIMEOUT 400 RUN_SERIAL ON)
# An env that throws at reset: every episode abandoned after learner.max_episode_attempts, the job ends.
add_test(NAME integration.abandon_failing_env
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/abandon_failing_env.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.abandon_failing_env PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL ON)
# 200 ms heartbeats and a 0.1 s env step: a stock worker takes the learner's settings and is never purged.
add_test(NAME integration.short_heartbeats
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/short_heartbeats.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.short_heartbeats PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL ON)
# A run dir that holds a run is refused to a second run (naming --resume) and left unchanged.
add_test(NAME integration.run_dir_reuse
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_dir_reuse.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.run_dir_reuse PROPERTIES LABELS integration TIMEOUT 200 RUN_SERIAL ON)
# The learner's max_message_bytes reaches the worker; a chunk beyond it fails its lease with the limit named.
add_test(NAME integration.message_size
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/message_size.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.message_size PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL ON)
# Every tool's JSON on stdout parses (escaped paths, early-stop reasons, non-finite figures as null).
fishrl_test(test_tool_json SOURCES test_tool_json.cpp LIBS nlohmann_json::nlohmann_json LABEL integration)
# cmake --install into a clean prefix and cpack -G DEB: contents, dependencies, units, a run from the package.
add_test(NAME integration.install_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_package.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.install_package PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL ON)
# deploy/slurm/ on a private single-node Slurm (munged, slurmctld, slurmd): sbatch, scancel + resubmit, array.
add_test(NAME integration.slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.slurm PROPERTIES LABELS integration TIMEOUT 1200 RUN_SERIAL ON)
# Learner and 2 workers in network namespaces through a bridge, 50 +- 10 ms and 2 % loss, a 20 s partition.
add_executable(lag_relay lag_relay.cpp)
target_compile_options(lag_relay PRIVATE ${FISHRL_WARNINGS})
set_target_properties(lag_relay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME integration.netns_partition
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_partition.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/tests/lag_relay)
set_tests_properties(integration.netns_partition PROPERTIES LABELS integration TIMEOUT 400 RUN_SERIAL ON)
# The flow-analysis tools (tools/episode, tools/flow) run as a user runs them.
fishrl_test(test_flow_tools SOURCES test_flow_tools.cpp LIBS fishrl_flow_analysis fishrl_ppo LABEL integration)
# network.curve: only the allowed worker's frames; no key, an unlisted key and a wrong server key refused.
add_test(NAME integration.curve_auth
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/curve_auth.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.curve_auth PROPERTIES LABELS integration TIMEOUT 200 RUN_SERIAL ON)
# The scaling benchmark's harness (tools/bench/scaling.sh) end to end on the 16-cell grid: both worker counts
# time their episodes and the median table comes out (its numbers are the benchmark's business, not a test's).
add_test(NAME integration.scaling_bench
         COMMAND bash ${CMAKE_SOURCE_DIR}/tools/bench/scaling.sh --bin ${CMAKE_BINARY_DIR}/bin --resolution 16
                 --episodes-per-worker 3 --rounds 1 --workers 2)
set_tests_properties(integration.scaling_bench PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL ON
  PASS_REGULAR_EXPRESSION "\\| 2 \\| [0-9.]+ \\| [0-9.]+ \\| [0-9]+ \\|"
  FAIL_REGULAR_EXPRESSION "scaling.sh: ")
# fishrl-bench machine: every probe prints a figure (their values are the machine's, not a test's), and a
# thread count it cannot compare with one is refused by name.
add_test(NAME integration.bench_machine COMMAND ${CMAKE_BINARY_DIR}/bin/fishrl-bench machine --threads 2)
set_tests_properties(integration.bench_machine PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL ON
  PASS_REGULAR_EXPRESSION "fork\\+join [0-9.]+ us a region, barrier [0-9.]+ us; compute speed-up [0-9.]+x.*triad 3 x 64 MB: [0-9.]+ GB/s")
add_test(NAME integration.bench_machine_bad_threads COMMAND ${CMAKE_BINARY_DIR}/bin/fishrl-bench machine --threads 1)
set_tests_properties(integration.bench_machine_bad_threads PROPERTIES LABELS integration TIMEOUT 30
  PASS_REGULAR_EXPRESSION "--threads must be 2..256 \\(got 1\\)")
# obs_convergence.py: the relative rms difference of observations between grids, on hand-made episodes.
add_test(NAME integration.obs_convergence
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/obs_convergence.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.obs_convergence PROPERTIES LABELS integration TIMEOUT 60
  PASS_REGULAR_EXPRESSION "obs_convergence: ok")
# plot_study.py --refined: the finals' refinement checks against the refined gait search, on hand-made data.
add_test(NAME integration.plot_study_refined
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_study_refined.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.plot_study_refined PROPERTIES LABELS integration TIMEOUT 120)
# deploy/run-study.sh's plan (--dry-run: seed ranges, skip/resume, --gaits-from, bad inputs) and study-summary.sh.
add_test(NAME integration.run_study_plan
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_study_plan.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.run_study_plan PROPERTIES LABELS integration TIMEOUT 60)
# Reproducible runs: Pendulum PPO with 1 and 3 workers (and the lag-1 throughput mode through a SIGKILL)
# writes byte-identical progress.csv, episodes.csv and checkpoints.
add_test(NAME integration.reproducible_ppo
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproducible_ppo.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.reproducible_ppo PROPERTIES LABELS integration TIMEOUT 600 RUN_SERIAL ON)
# The 16-cell pipeline with 1 worker and with 2 through a SIGKILL and --resume: byte-identical progress.csv,
# summary.csv and checkpoints.
add_test(NAME integration.reproducible_pipeline
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproducible_pipeline.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(integration.reproducible_pipeline PROPERTIES LABELS integration TIMEOUT 900 RUN_SERIAL ON)
