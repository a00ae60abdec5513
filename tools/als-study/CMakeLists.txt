# als-study: the offline study CLI over libals (no DDS).
find_package(CLI11 REQUIRED)
add_executable(als-study main.cpp)
target_link_libraries(als-study PRIVATE als::core als::config als::analysis CLI11::CLI11 als::warnings)
install(TARGETS als-study RUNTIME DESTINATION bin)
