# ABI tests: fixture libraries that misbehave, each in its own folder (never in the plugin dir).
set(LVO_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
# case id -> name: 0 good, 1 wrong major, 2 newer minor, 3 no entry point, 4 throwing create,
# 5 an ABI 1.0 frontend (vtable without prepare); two libraries with the same plugin name.
set(_cases "good:0:fixture_good" "wrong_major:1:fixture_major" "newer_minor:2:fixture_minor"
           "no_entry:3:fixture_noentry" "throwing_create:4:fixture_throws" "dup_a:0:fixture_dup" "dup_b:0:fixture_dup"
           "abi10_frontend:5:fixture_abi10")
set(_fixture_targets "")
foreach(c ${_cases})
  string(REPLACE ":" ";" parts ${c})
  list(GET parts 0 dir)
  list(GET parts 1 id)
  list(GET parts 2 name)
  set(t lvo_abi_fixture_${dir})
  add_library(${t} MODULE fixtures/fixture_plugins.cpp)
  target_link_libraries(${t} PRIVATE lvo::sdk)
  target_compile_definitions(${t} PRIVATE LVO_FIXTURE_CASE=${id} LVO_FIXTURE_NAME="${name}")
  set_target_properties(${t} PROPERTIES PREFIX "" OUTPUT_NAME fixture LIBRARY_OUTPUT_DIRECTORY ${LVO_FIXTURE_DIR}/${dir})
  list(APPEND _fixture_targets ${t})
endforeach()

add_executable(lvo_abi_tests abi_test.cpp prepare_trampoline_test.cpp)
target_link_libraries(lvo_abi_tests PRIVATE lvo_test_support lvo_framework GTest::gtest_main lvo_warnings)
target_compile_definitions(lvo_abi_tests PRIVATE LVO_FIXTURE_DIR="${LVO_FIXTURE_DIR}")
add_dependencies(lvo_abi_tests ${_fixture_targets})
gtest_discover_tests(lvo_abi_tests DISCOVERY_TIMEOUT 60)
