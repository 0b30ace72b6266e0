# Algorithms shared by the orb, brisk and klt frontends: wrap-around padding, grid bucketing,
# frame-view checks, descriptor matching, the descriptor and KLT frontends themselves. Static
# and position independent: linked into each plugin module and into the image plugin tests.
add_library(lvo_frontend_common STATIC
  wrap_padding.cpp
  grid_bucketing.cpp
  frame_input.cpp
  pixel_match.cpp
  descriptor_matching.cpp
  feature_detectors.cpp
  descriptor_frontend.cpp
  klt_tracker.cpp
  frontend_params.cpp
  motion_prediction.cpp
  orb_detection.cpp
  brisk_detection.cpp)
set_target_properties(lvo_frontend_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lvo_frontend_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lvo_frontend_common
  PUBLIC lvo::sdk opencv_core opencv_imgproc opencv_features2d opencv_video
  PRIVATE lvo_warnings)
