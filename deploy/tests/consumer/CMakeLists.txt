# A tiny program outside the project, built against an installed als.
cmake_minimum_required(VERSION 3.25)
project(als_consumer LANGUAGES CXX)
find_package(als 0.1 REQUIRED)
add_executable(als_consumer main.cpp)
target_link_libraries(als_consumer PRIVATE als::core als::analysis)
