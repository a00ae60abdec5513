# als::runtime: what the programs share beyond libals and the wire contract:
# the clock, real-time thread set-up, the [dds] settings, the plan on the
# wire, latency percentiles and histograms, and the log.
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(als_runtime src/clock.cpp src/realtime.cpp src/dds_settings.cpp src/wire_plan.cpp src/latency.cpp
  src/logging.cpp)
add_library(als::runtime ALIAS als_runtime)
target_include_directories(als_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_runtime PUBLIC als::core als::config als::dds spdlog::spdlog PkgConfig::SYSTEMD
  PRIVATE als::warnings)
