cmake_minimum_required(VERSION 3.22)
project(lidarvo VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: odometry speed is part of the product.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Plugins are built with hidden visibility: only the C entry point is exported.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)

option(LVO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LVO_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

include(GNUInstallDirs)

# Build tree layout the README and the tests rely on:
#   build/bin/lvo            the CLI
#   build/lib/lvo/plugins/   every plugin shared library
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(LVO_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/lvo/plugins)
set(LVO_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/lvo/plugins)

add_library(lvo_warnings INTERFACE)
target_compile_options(lvo_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(LVO_WARNINGS_AS_ERRORS)
  target_compile_options(lvo_warnings INTERFACE -Werror)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(LvoOpenCV REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Boost 1.70 REQUIRED COMPONENTS filesystem)
find_package(Threads REQUIRED)

add_subdirectory(sdk)
add_subdirectory(framework)
add_subdirectory(plugins)
add_subdirectory(tools)

# Micro-benchmarks of the hot kernels (Google Benchmark, optional): `--target bench` runs them.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()

if(LVO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# libFuzzer targets for the bag and pcap parsers (ctest label "fuzz"; only when a clang is found).
if(LVO_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
