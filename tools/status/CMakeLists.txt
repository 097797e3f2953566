add_executable(fishrl-status main.cpp)
target_link_libraries(fishrl-status PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(fishrl-status PRIVATE ${FISHRL_WARNINGS})
