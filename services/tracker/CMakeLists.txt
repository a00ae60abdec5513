# als::tracker: the tracker daemon as a library. The core (table, ledgers,
# plans, retirement, coasting by deadline) has no DDS in it; the DDS shell
# reads into it and writes out of it; the daemon adds signals, the log, the
# status topic and the systemd watchdog.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
add_library(als_tracker_core src/config.cpp src/core.cpp)
add_library(als::tracker_core ALIAS als_tracker_core)
target_include_directories(als_tracker_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_tracker_core PUBLIC als::runtime Boost::headers PRIVATE als::warnings)

add_library(als_tracker src/dds_tracker.cpp src/event_log.cpp src/daemon.cpp src/operator_endpoints.cpp)
add_library(als::tracker ALIAS als_tracker)
target_link_libraries(als_tracker PUBLIC als::tracker_core als::http als::dds Threads::Threads PRIVATE als::version als::warnings)
