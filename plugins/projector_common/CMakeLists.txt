# Algorithms shared by the four projectors (auto-exposure, beam uniformity, tone and range
# mapping, scan-view checks). Static and position independent: linked into each plugin module
# and into the image plugin tests.
add_library(lvo_projector_common STATIC
  auto_exposure.cpp
  beam_uniformity.cpp
  tone_mapping.cpp
  range_mapping.cpp
  scan_input.cpp
  photon_projector.cpp
  range_projector.cpp
  projector_params.cpp)
set_target_properties(lvo_projector_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lvo_projector_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lvo_projector_common PUBLIC lvo::sdk opencv_core opencv_imgproc PRIVATE lvo_warnings)
