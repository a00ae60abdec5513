find_package(CLI11 REQUIRED)
add_executable(als-sim main.cpp sim_config.cpp)
target_link_libraries(als-sim PRIVATE als::runtime als::analysis CLI11::CLI11 als::warnings)
install(TARGETS als-sim RUNTIME DESTINATION bin)
