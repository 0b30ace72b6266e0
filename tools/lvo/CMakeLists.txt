# The `lvo` CLI: main.cpp dispatches to the subcommands, one cmd_<name>.cpp each.
file(GLOB LVO_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(lvo main.cpp args.cpp ${LVO_CLI_COMMANDS})
target_link_libraries(lvo PRIVATE lvo_framework lvo_warnings)
target_compile_definitions(lvo PRIVATE LVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS lvo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
