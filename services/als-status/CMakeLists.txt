add_executable(als-status main.cpp)
target_link_libraries(als-status PRIVATE als::status als::cli als::warnings)
install(TARGETS als-status RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
