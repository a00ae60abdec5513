# als::runtime: what the programs share beyond libals and the wire contract:
# the clock, real-time thread set-up, the [dds] settings, the plan on the
# wire, latency percentiles and histograms, the log, and the operator's
# [http] settings. The operator's HTTP server (Boost.Beast) is als::http, apart,
# so the tracker's core and what fuzzes it do not carry it.
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# The plan and the pitch command on the wire and back, apart from any DDS
# library (the offline study re-runs recorded feeds with them).
add_library(als_wire_plan src/wire_plan.cpp src/wire_command.cpp)
add_library(als::wire_plan ALIAS als_wire_plan)
target_include_directories(als_wire_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_wire_plan PUBLIC als::wire_types als::core PRIVATE als::warnings)

add_library(als_runtime src/clock.cpp src/realtime.cpp src/dds_settings.cpp src/latency.cpp
  src/logging.cpp src/metrics.cpp src/http_settings.cpp src/wire_json.cpp src/plan_request.cpp
  src/fleet_table.cpp src/plan_publisher.cpp)
add_library(als::runtime ALIAS als_runtime)
target_include_directories(als_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_runtime PUBLIC als::wire_plan als::core als::config als::dds spdlog::spdlog PkgConfig::SYSTEMD
  Boost::headers Threads::Threads als::version
  PRIVATE als::warnings)

# The operator's HTTP endpoints: Prometheus metrics, health, the console's
# page and WebSocket upgrade.
add_library(als_http src/http_server.cpp)
add_library(als::http ALIAS als_http)
target_link_libraries(als_http PUBLIC als::runtime Boost::headers PRIVATE als::warnings)
