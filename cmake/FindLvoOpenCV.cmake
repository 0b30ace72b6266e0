# Finds the OpenCV modules lidarvo uses and defines imported targets opencv_<module>.
# Debian ships OpenCVConfig.cmake only in the meta package libopencv-dev (which pulls in every
# module); with just the per-module -dev packages installed we locate headers and libraries here.
set(_lvo_opencv_modules core imgproc features2d video imgcodecs calib3d flann)
find_package(OpenCV QUIET CONFIG COMPONENTS core)
if(OpenCV_FOUND)
  return()
endif()
find_path(LVO_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m ${_lvo_opencv_modules})
  find_library(LVO_OPENCV_${m}_LIBRARY opencv_${m})
  if(LVO_OPENCV_${m}_LIBRARY AND NOT TARGET opencv_${m})
    add_library(opencv_${m} SHARED IMPORTED)
    set_target_properties(opencv_${m} PROPERTIES
      IMPORTED_LOCATION ${LVO_OPENCV_${m}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${LVO_OPENCV_INCLUDE_DIR})
  endif()
endforeach()
foreach(m core imgproc features2d video imgcodecs)
  if(NOT TARGET opencv_${m})
    message(FATAL_ERROR "OpenCV module ${m} not found: run tools/install_deps.sh (apt package libopencv-${m}-dev)")
  endif()
endforeach()
