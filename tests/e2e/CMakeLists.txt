# End-to-end tests: the `lvo` CLI as a user runs it (exit codes, files written).
add_executable(lvo_e2e_tests cli_test.cpp cli_runner.cpp)
target_link_libraries(lvo_e2e_tests PRIVATE lvo_test_support lvo_framework GTest::gtest_main lvo_warnings)
add_dependencies(lvo_e2e_tests lvo)
gtest_discover_tests(lvo_e2e_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS e2e)
