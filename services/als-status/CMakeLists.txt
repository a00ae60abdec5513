find_package(CLI11 REQUIRED)
add_executable(als-status main.cpp)
target_link_libraries(als-status PRIVATE als::runtime CLI11::CLI11 als::warnings)
install(TARGETS als-status RUNTIME DESTINATION bin)
