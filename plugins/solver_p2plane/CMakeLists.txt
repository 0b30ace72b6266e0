# Pose solver "p2plane": dense point-to-plane refinement on the organized range images, seeded by
# the feature estimate. The algorithm is a static library (plain Eigen, no ABI types) so the
# geometry tests can drive it directly; the plugin is the thin ABI adapter on top. Static + PIC
# because it is linked into a MODULE library.
add_library(lvo_p2plane_core STATIC
  src/beam_model.cpp
  src/plane_normals.cpp
  src/dense_samples.cpp
  src/sweep_timing.cpp
  src/sweep_undo.cpp
  src/current_sweep.cpp
  src/point_to_plane_solver.cpp)
set_target_properties(lvo_p2plane_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lvo_p2plane_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lvo_p2plane_core PUBLIC lvo_geometry_common Eigen3::Eigen PRIVATE lvo_warnings)

lvo_add_plugin(solver_p2plane SOURCES p2plane_plugin.cpp
               LIBRARIES lvo_p2plane_core lvo_geometry_common lvo_warnings Eigen3::Eigen)
