# als::sim: the plant simulator as a library (its DDS session, fault
# schedule, command ledger, the lockstep and real-time runners, the
# summary); als-sim is its command line.
add_library(als_sim src/config.cpp src/fault_schedule.cpp src/command_ledger.cpp src/session.cpp src/summary.cpp
  src/simulator.cpp src/lockstep.cpp src/realtime.cpp src/metrics_endpoint.cpp src/flight.cpp)
add_library(als::sim ALIAS als_sim)
target_include_directories(als_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_sim PUBLIC als::runtime als::http als::measures PRIVATE als::version als::warnings)

add_executable(als-sim main.cpp)
target_link_libraries(als-sim PRIVATE als::sim als::cli als::warnings)
install(TARGETS als-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
