# The plugin SDK: C ABI header + header-only C++ wrapper. Nothing here links the host's libraries.
add_library(lvo_sdk INTERFACE)
add_library(lvo::sdk ALIAS lvo_sdk)
set_target_properties(lvo_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(lvo_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(lvo_sdk INTERFACE cxx_std_17)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/LvoPlugin.cmake)
set(LVO_ADD_PLUGIN_LOADED TRUE PARENT_SCOPE)

# ABI version, read from abi.h so there is one source of truth.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/lvo/sdk/abi.h _abi REGEX "#define LVO_ABI_M(AJOR|INOR) ")
string(REGEX REPLACE ".*LVO_ABI_MAJOR ([0-9]+).*" "\\1" LVO_ABI_MAJOR "${_abi}")
string(REGEX REPLACE ".*LVO_ABI_MINOR ([0-9]+).*" "\\1" LVO_ABI_MINOR "${_abi}")

# Install: headers, the interface target and the package config (find_package(lvo_sdk)).
include(CMakePackageConfigHelpers)
install(DIRECTORY include/lvo/sdk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lvo)
install(TARGETS lvo_sdk EXPORT lvo_sdkTargets)
set(LVO_SDK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lvo_sdk)
install(EXPORT lvo_sdkTargets NAMESPACE lvo:: DESTINATION ${LVO_SDK_CMAKE_DIR})
configure_package_config_file(cmake/lvo_sdkConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lvo_sdkConfig.cmake INSTALL_DESTINATION ${LVO_SDK_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lvo_sdkConfigVersion.cmake
  VERSION ${LVO_ABI_MAJOR}.${LVO_ABI_MINOR} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lvo_sdkConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/lvo_sdkConfigVersion.cmake
  cmake/LvoPlugin.cmake DESTINATION ${LVO_SDK_CMAKE_DIR})
