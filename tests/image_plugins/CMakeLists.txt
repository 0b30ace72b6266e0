# Tests of the image-side algorithms (projectors, frontends) called directly, without the host.
file(GLOB LVO_IMAGE_PLUGIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(lvo_image_plugin_tests ${LVO_IMAGE_PLUGIN_TEST_SOURCES})
target_link_libraries(lvo_image_plugin_tests PRIVATE
  lvo_projector_common lvo_frontend_common lvo_test_support GTest::gtest_main lvo_warnings
  opencv_core opencv_imgproc opencv_features2d opencv_video)
gtest_discover_tests(lvo_image_plugin_tests TEST_PREFIX "image_plugins." DISCOVERY_TIMEOUT 60)
