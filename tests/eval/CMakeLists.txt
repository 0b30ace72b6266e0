# Evaluation (lvo eval / lvo compare library), plots and the voxel map; eval_cli_test.cpp runs
# build/bin/lvo.
file(GLOB LVO_EVAL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(lvo_eval_tests ${LVO_EVAL_TEST_SOURCES})
target_link_libraries(lvo_eval_tests PRIVATE lvo_framework lvo_test_support GTest::gtest_main Eigen3::Eigen
                      opencv_core opencv_imgcodecs lvo_warnings)
add_dependencies(lvo_eval_tests lvo)
include(GoogleTest)
gtest_discover_tests(lvo_eval_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX eval.)
