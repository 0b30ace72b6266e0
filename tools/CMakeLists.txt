if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lvo/CMakeLists.txt)
  add_subdirectory(lvo)
endif()
