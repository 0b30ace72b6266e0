add_executable(lvo main.cpp args.cpp cmd_run.cpp cmd_check.cpp cmd_plugins.cpp)
target_link_libraries(lvo PRIVATE lvo_framework lvo_warnings)
install(TARGETS lvo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
