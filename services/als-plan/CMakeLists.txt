add_executable(als-plan main.cpp)
target_link_libraries(als-plan PRIVATE als::runtime als::cli als::warnings)
install(TARGETS als-plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
