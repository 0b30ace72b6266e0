# Accuracy regression (issue 8, ctest -L accuracy): every shipped config through `lvo run` on short
# simulated sequences, per-step error bounded by its measured value; the corridor degeneracy.
add_executable(lvo_accuracy_tests accuracy_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../e2e/cli_runner.cpp)
target_link_libraries(lvo_accuracy_tests PRIVATE lvo_test_support lvo_framework GTest::gtest_main lvo_warnings)
# Simulated sequences are cached here across runs (delete the folder to re-simulate).
target_compile_definitions(lvo_accuracy_tests PRIVATE LVO_ACCURACY_DATA_DIR="${CMAKE_CURRENT_BINARY_DIR}/data")
add_dependencies(lvo_accuracy_tests lvo)
gtest_discover_tests(lvo_accuracy_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS accuracy TIMEOUT 240)
