# Simulator (lvo sim / lvo demo): packet encoder and pcap writer round trips, sensor geometry
# against analytic planes, ground-truth convention, determinism, real metadata, CLI.
file(GLOB LVO_SIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(lvo_sim_tests ${LVO_SIM_TEST_SOURCES})
target_link_libraries(lvo_sim_tests PRIVATE lvo_framework lvo_test_support GTest::gtest_main Eigen3::Eigen lvo_warnings)
# The runner and CLI tests need the binary and the default pipeline's plugins.
add_dependencies(lvo_sim_tests lvo projector_ambient frontend_klt rejector_ransac solver_umeyama)
include(GoogleTest)
gtest_discover_tests(lvo_sim_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX sim.)
