# Geometry: rigid fit, RANSAC, robust refinement (lvo_geometry_common), 3D lifting (framework) and
# the dense point-to-plane solver (lvo_p2plane_core, plugin p2plane).
file(GLOB LVO_GEOMETRY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(lvo_geometry_tests ${LVO_GEOMETRY_TEST_SOURCES})
target_link_libraries(lvo_geometry_tests PRIVATE lvo_geometry_common lvo_p2plane_core lvo_framework lvo_test_support
                      GTest::gtest_main Eigen3::Eigen lvo_warnings)
include(GoogleTest)
gtest_discover_tests(lvo_geometry_tests TEST_PREFIX "geometry." DISCOVERY_TIMEOUT 60)
