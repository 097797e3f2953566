add_executable(fishrl-keys main.cpp)
target_link_libraries(fishrl-keys PRIVATE fishrl_common)
target_compile_options(fishrl-keys PRIVATE ${FISHRL_WARNINGS})
