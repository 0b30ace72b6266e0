lvo_add_plugin(rejector_ransac SOURCES ransac_plugin.cpp
               LIBRARIES lvo_geometry_common lvo_warnings Eigen3::Eigen)
