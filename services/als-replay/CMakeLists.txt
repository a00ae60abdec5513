add_executable(als-replay main.cpp)
target_link_libraries(als-replay PRIVATE als::replayer als::runtime als::cli als::warnings)
install(TARGETS als-replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
