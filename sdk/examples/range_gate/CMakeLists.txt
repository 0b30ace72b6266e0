# An out-of-tree lidarvo plugin, built against the INSTALLED SDK:
#   cmake -S sdk/examples/range_gate -B build-example -DCMAKE_PREFIX_PATH=<lidarvo install prefix>
#   cmake --build build-example
#   LVO_PLUGIN_PATH=$PWD/build-example lvo plugins
cmake_minimum_required(VERSION 3.16)
project(lvo_example_range_gate LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(lvo_sdk 1.0 REQUIRED)   # provides lvo::sdk and lvo_add_plugin()

# Put the library in the build folder itself so LVO_PLUGIN_PATH can point there.
set(LVO_PLUGIN_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
lvo_add_plugin(example_range_gate SOURCES range_gate.cpp)
