# fishrl-validate: BDIM validation cases (cases.cpp is shared with tests/physics).
add_library(fishrl_validate_cases STATIC cases.cpp control_volume.cpp heaving_cylinder.cpp)
target_include_directories(fishrl_validate_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_validate_cases PUBLIC fishrl_cfd nlohmann_json::nlohmann_json)
target_compile_options(fishrl_validate_cases PRIVATE ${FISHRL_WARNINGS})

add_executable(fishrl-validate main.cpp)
target_link_libraries(fishrl-validate PRIVATE fishrl_validate_cases)
target_compile_options(fishrl-validate PRIVATE ${FISHRL_WARNINGS})
