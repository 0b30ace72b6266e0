# Method tests: whole pipelines (every frontend, several projectors) on real scans with known motion.
add_executable(lvo_method_tests exact_motion_test.cpp)
target_link_libraries(lvo_method_tests PRIVATE lvo_test_support lvo_framework GTest::gtest_main lvo_warnings)
gtest_discover_tests(lvo_method_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS method)
