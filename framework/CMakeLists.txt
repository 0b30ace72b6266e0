# The host library: scan model, readers, plugin loading, YAML graph, runner, evaluation.
# Boost, yaml-cpp and spdlog are used here only (never in sdk/ or plugins/).
file(GLOB_RECURSE LVO_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

add_library(lvo_framework STATIC ${LVO_FRAMEWORK_SOURCES})
target_include_directories(lvo_framework PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(lvo_framework
  PUBLIC lvo_sdk Eigen3::Eigen opencv_core spdlog::spdlog
  PRIVATE lvo_warnings yaml-cpp Boost::filesystem ${CMAKE_DL_LIBS} Threads::Threads
          opencv_imgproc opencv_imgcodecs)
# Bag chunk compression (src/rosbag/chunk_codec.cpp): liblz4 frame API and libbz2.
find_library(LVO_LZ4_LIBRARY NAMES lz4 REQUIRED)
find_library(LVO_BZ2_LIBRARY NAMES bz2 REQUIRED)
target_link_libraries(lvo_framework PRIVATE ${LVO_LZ4_LIBRARY} ${LVO_BZ2_LIBRARY})
# Where the host looks for plugins after plugin_dirs and LVO_PLUGIN_PATH: the build tree's
# plugin folder, and the install prefix's (relative to the executable, so an install moves).
target_compile_definitions(lvo_framework PRIVATE
  LVO_BUILD_PLUGIN_DIR="${LVO_PLUGIN_OUTPUT_DIR}"
  LVO_INSTALL_PLUGIN_SUBDIR="${LVO_PLUGIN_INSTALL_DIR}")
