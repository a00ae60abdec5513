# als::console: the operator's live view as a library: DDS (read-only) to
# JSON, the Foxglove WebSocket protocol, alarms, the bundled page's server.
find_package(Boost 1.74 REQUIRED)
add_library(als_console src/console.cpp src/foxglove.cpp src/alarms.cpp)
add_library(als::console ALIAS als_console)
target_include_directories(als_console PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_console PUBLIC als::runtime als::http als::dds Boost::headers PRIVATE als::version als::warnings)
