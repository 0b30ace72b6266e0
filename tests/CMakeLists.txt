include(GoogleTest)

# Helpers every test binary shares (locating ../shared/data, temp dirs, running the CLI).
add_library(lvo_test_support STATIC support/test_data.cpp support/synthetic_scan.cpp)
target_include_directories(lvo_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lvo_test_support PUBLIC GTest::gtest lvo_framework PRIVATE lvo_warnings)
target_compile_definitions(lvo_test_support PRIVATE
  LVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LVO_BINARY_DIR="${PROJECT_BINARY_DIR}")

# Unit tests of the host: one binary for everything under tests/unit/.
file(GLOB LVO_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(lvo_unit_tests ${LVO_UNIT_TEST_SOURCES})
target_link_libraries(lvo_unit_tests PRIVATE lvo_test_support lvo_framework GTest::gtest_main lvo_warnings yaml-cpp
                      opencv_imgproc)
gtest_discover_tests(lvo_unit_tests DISCOVERY_TIMEOUT 60)

# Every other folder with a CMakeLists.txt (abi/, contract/, e2e/, ...) adds its own binaries.
file(GLOB LVO_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${LVO_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
