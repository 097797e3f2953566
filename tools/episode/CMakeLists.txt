add_executable(fishrl-episode main.cpp)
target_link_libraries(fishrl-episode PRIVATE fishrl_env fishrl_common)
target_compile_options(fishrl-episode PRIVATE ${FISHRL_WARNINGS})
