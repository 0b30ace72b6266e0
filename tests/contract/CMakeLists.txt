# Contract tests: every plugin of a kind the host finds must pass the same tests.
add_executable(lvo_contract_tests contract_test.cpp)
target_link_libraries(lvo_contract_tests PRIVATE lvo_test_support lvo_framework GTest::gtest_main lvo_warnings)
gtest_discover_tests(lvo_contract_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS contract)
