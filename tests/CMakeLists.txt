# Unit tests (label unit), the 2-core integration tests (label integration), physics validations (label physics).
include(GoogleTest)

function(fishrl_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_options(${name} PRIVATE ${FISHRL_WARNINGS})
  target_compile_definitions(${name} PRIVATE FISHRL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" FISHRL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(soak)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/physics/CMakeLists.txt)
  add_subdirectory(physics)
endif()
