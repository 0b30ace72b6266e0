# Rigid-motion math shared by the `ransac` rejector and the `umeyama` solver: plain Eigen, no ABI
# types, so the unit tests can exercise it without loading a plugin. Static + PIC because it is
# linked into MODULE libraries (CMAKE_POSITION_INDEPENDENT_CODE is ON; stated again so the
# library stays usable if that global changes).
add_library(lvo_geometry_common STATIC
  src/rigid_motion.cpp
  src/point_spread.cpp
  src/umeyama.cpp
  src/robust_refine.cpp
  src/ransac.cpp
  src/sweep_velocity_refine.cpp)
set_target_properties(lvo_geometry_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lvo_geometry_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lvo_geometry_common PUBLIC Eigen3::Eigen PRIVATE lvo_warnings)
