find_package(benchmark REQUIRED)
add_executable(als_bench loop_bench.cpp)
target_link_libraries(als_bench PRIVATE als::core benchmark::benchmark als::warnings)

find_package(CLI11 REQUIRED)
add_executable(dds_echo dds_echo.cpp)
target_link_libraries(dds_echo PRIVATE als::runtime als::cli als::warnings)

add_executable(als_surface_bench surface_bench.cpp)
target_link_libraries(als_surface_bench PRIVATE als::analysis benchmark::benchmark als::warnings)

add_executable(als_record_bench record_bench.cpp)
target_link_libraries(als_record_bench PRIVATE als::record benchmark::benchmark als::warnings)

add_executable(als_montecarlo_bench montecarlo_bench.cpp)
target_link_libraries(als_montecarlo_bench PRIVATE als::analysis als::config benchmark::benchmark als::warnings)

add_executable(als_tracker_bench tracker_bench.cpp)
target_link_libraries(als_tracker_bench PRIVATE als::tracker_core benchmark::benchmark als::warnings)
