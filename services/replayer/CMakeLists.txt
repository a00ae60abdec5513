# The replayer: a recording's feed into the tracker on the domain, its
# commands compared (als::record); als-replay is its main.
add_library(als_replayer src/replayer.cpp)
add_library(als::replayer ALIAS als_replayer)
target_include_directories(als_replayer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_replayer PUBLIC als::record als::runtime als::cli PRIVATE als::warnings)
