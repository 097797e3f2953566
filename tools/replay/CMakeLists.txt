add_executable(fishrl-replay replay_main.cpp replay_verify.cpp replay_csv.cpp replay_feed.cpp)
target_link_libraries(fishrl-replay PRIVATE fishrl_common cppzmq)
target_compile_options(fishrl-replay PRIVATE ${FISHRL_WARNINGS})
