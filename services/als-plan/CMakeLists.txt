add_executable(als-plan main.cpp)
target_link_libraries(als-plan PRIVATE als::plan als::cli als::warnings)
install(TARGETS als-plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
