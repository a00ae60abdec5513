find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_executable(als-tracker main.cpp tracker.cpp tracker_config.cpp)
target_link_libraries(als-tracker PRIVATE als::runtime CLI11::CLI11 spdlog::spdlog Boost::headers Threads::Threads
  PkgConfig::SYSTEMD
  als::warnings)
install(TARGETS als-tracker RUNTIME DESTINATION bin)
