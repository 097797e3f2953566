cmake_minimum_required(VERSION 3.18)
project(fishrl VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Our own code builds warnings-clean; generated and third-party code is not held to it.
set(FISHRL_WARNINGS -Wall -Wextra -Wno-unused-parameter)

find_package(Threads REQUIRED)
# OpenMP (GCC's libgomp) for the flow solver's row loops only (worker/cfd; FlowParams::threads).
find_package(OpenMP REQUIRED)
find_package(Protobuf REQUIRED)
find_package(cppzmq REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PNG REQUIRED)
find_package(Torch REQUIRED)
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

enable_testing()

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(worker)
add_subdirectory(learner)
add_subdirectory(tools)
add_subdirectory(tests)
add_subdirectory(deploy/package)
