cmake_minimum_required(VERSION 3.25)
project(seampath VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(SEAMPATH_BUILD_TESTS "Build unit, contract and e2e tests" ON)
option(SEAMPATH_BUILD_BENCH "Build benchmarks" ON)

include(cmake/SeampathDependencies.cmake)
include(cmake/SeampathHelpers.cmake)

# Warnings for our own targets only (third-party headers are included as SYSTEM).
add_library(seampath_warnings INTERFACE)
target_compile_options(seampath_warnings INTERFACE -Wall -Wextra)
# GCC 12 reports false -Wrestrict on ordinary std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(seampath_warnings INTERFACE -Wno-restrict)
endif()

add_subdirectory(proto-json)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tools)

include(cmake/SeampathLayering.cmake)
seampath_check_layering(
  seampath_geometry seampath_json seampath_geometry_json seampath_parallel seampath_memory seampath_raycast
  seampath_mesh seampath_cloud seampath_path seampath_imaging seampath_http seampath_artifacts seampath_service)

if(SEAMPATH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
