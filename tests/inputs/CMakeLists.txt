# Input tests (issue 6): ROS1 bags, PointCloud2 layouts, KITTI/PCD/PLY folders, live UDP, lvo
# convert/replay, damaged files. Real-data tests skip when ../shared/data is absent.
file(GLOB LVO_INPUT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(lvo_input_tests ${LVO_INPUT_TEST_SOURCES} input_test_util.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../e2e/cli_runner.cpp)
target_include_directories(lvo_input_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lvo_input_tests PRIVATE lvo_test_support lvo_framework GTest::gtest_main lvo_warnings)
add_dependencies(lvo_input_tests lvo)
gtest_discover_tests(lvo_input_tests TEST_PREFIX inputs. DISCOVERY_TIMEOUT 60 PROPERTIES LABELS inputs TIMEOUT 120)
