add_executable(als-record main.cpp)
target_link_libraries(als-record PRIVATE als::recorder als::runtime als::cli als::warnings)
install(TARGETS als-record RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
