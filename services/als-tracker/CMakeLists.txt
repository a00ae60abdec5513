add_executable(als-tracker main.cpp)
target_link_libraries(als-tracker PRIVATE als::tracker als::cli als::warnings)
install(TARGETS als-tracker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
