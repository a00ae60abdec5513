# als::tracker: the tracker daemon as a library. The core (table, ledgers,
# plans, retirement, coasting by deadline, and its configuration sections)
# builds and links without DDS or the wire types (tests/core_alone_check.py
# proves it); the DDS shell reads into it and writes out of it; the daemon
# adds signals, the log, the status topic and the systemd watchdog.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
add_library(als_tracker_core src/core.cpp src/command.cpp src/core_config.cpp)
add_library(als::tracker_core ALIAS als_tracker_core)
target_include_directories(als_tracker_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_tracker_core PUBLIC als::core als::runtime_base Boost::headers PRIVATE als::warnings)

# The core's inputs and outputs on the wire: for the shell, and the offline re-run.
add_library(als_tracker_wire src/wire.cpp)
add_library(als::tracker_wire ALIAS als_tracker_wire)
target_link_libraries(als_tracker_wire PUBLIC als::tracker_core als::wire_plan PRIVATE als::warnings)

add_library(als_tracker src/config.cpp src/dds_tracker.cpp src/event_log.cpp src/daemon.cpp src/operator_endpoints.cpp)
add_library(als::tracker ALIAS als_tracker)
target_link_libraries(als_tracker PUBLIC als::tracker_core als::tracker_wire als::runtime als::http als::dds Threads::Threads PRIVATE als::version als::warnings)
