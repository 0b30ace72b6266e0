# The plugin SDK: C ABI header + header-only C++ wrapper. Nothing here links the host's libraries.
add_library(lvo_sdk INTERFACE)
add_library(lvo::sdk ALIAS lvo_sdk)
target_include_directories(lvo_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(lvo_sdk INTERFACE cxx_std_17)
