lvo_add_plugin(solver_umeyama SOURCES umeyama_plugin.cpp
               LIBRARIES lvo_geometry_common lvo_warnings Eigen3::Eigen)
