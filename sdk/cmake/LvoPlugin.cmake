# lvo_add_plugin(<target> SOURCES <files...> [LIBRARIES <libs...>])
# Builds one plugin shared library against the SDK: hidden visibility (only the C entry point
# is exported), no "lib" prefix, output in the plugin folder the host searches.
function(lvo_add_plugin target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE lvo::sdk ${ARG_LIBRARIES})
  # A MODULE may have undefined symbols; a plugin must not: fail at link time, not at dlopen.
  target_link_options(${target} PRIVATE LINKER:--no-undefined)
  set_target_properties(${target} PROPERTIES
    PREFIX "lvo_"
    CXX_VISIBILITY_PRESET hidden
    C_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(DEFINED LVO_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${LVO_PLUGIN_OUTPUT_DIR})
  endif()
  if(DEFINED LVO_PLUGIN_INSTALL_DIR)
    install(TARGETS ${target} LIBRARY DESTINATION ${LVO_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
