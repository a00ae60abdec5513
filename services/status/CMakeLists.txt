# als::status: als-status as a library: the status topic followed (its
# pages put together, JSON lines) and the fleet table.
add_library(als_status src/follow.cpp src/fleet_table.cpp)
add_library(als::status ALIAS als_status)
target_include_directories(als_status PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_status PUBLIC als::runtime PRIVATE als::warnings)
