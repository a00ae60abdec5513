find_package(benchmark REQUIRED)
add_executable(als_bench loop_bench.cpp)
target_link_libraries(als_bench PRIVATE als::core benchmark::benchmark als::warnings)
