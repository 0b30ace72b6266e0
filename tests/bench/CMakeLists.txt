# lvo bench: statistics, JSON, the two-stage runner and 1- vs 2-thread identity (issue 7).
add_executable(lvo_bench_tests bench_test.cpp pipelined_run_test.cpp)
target_link_libraries(lvo_bench_tests PRIVATE lvo_test_support lvo_framework GTest::gtest_main lvo_warnings)
target_include_directories(lvo_bench_tests PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)  # runner/pipelined_run.hpp
gtest_discover_tests(lvo_bench_tests TEST_PREFIX "bench." DISCOVERY_TIMEOUT 60)
