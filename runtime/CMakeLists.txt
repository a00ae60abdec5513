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
# The plan and the track states on the wire and back, apart from any DDS
# library (the offline study re-runs recorded feeds with them).
add_library(als_wire_plan src/wire_plan.cpp)
add_library(als::wire_plan ALIAS als_wire_plan)
target_include_directories(als_wire_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_wire_plan PUBLIC als::wire_types als::core PRIVATE als::warnings)

# als::runtime_base: the part without DDS or the wire types (the clock,
# real-time set-up, latency, metrics, the log, the [http] and [realtime]
# settings): what the tracker's core needs, which must build without DDS.
add_library(als_runtime_base src/clock.cpp src/realtime.cpp src/latency.cpp src/logging.cpp src/metrics.cpp
  src/http_settings.cpp)
add_library(als::runtime_base ALIAS als_runtime_base)
target_include_directories(als_runtime_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_runtime_base PUBLIC als::core als::config spdlog::spdlog PkgConfig::SYSTEMD Boost::headers
  Threads::Threads als::version
  PRIVATE als::warnings)

add_library(als_runtime src/dds_settings.cpp src/wire_json.cpp)
add_library(als::runtime ALIAS als_runtime)
target_link_libraries(als_runtime PUBLIC als::runtime_base als::wire_plan als::dds PRIVATE als::warnings)

# The operator's HTTP endpoints: Prometheus metrics, health, the console's
# page and WebSocket upgrade.
add_library(als_http src/http_server.cpp)
add_library(als::http ALIAS als_http)
target_link_libraries(als_http PUBLIC als::runtime_base Boost::headers PRIVATE als::warnings)
