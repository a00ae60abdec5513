add_library(als_runtime runtime.cpp realtime.cpp)
add_library(als::runtime ALIAS als_runtime)
target_include_directories(als_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(als_runtime PUBLIC als::core als::config als::dds PRIVATE als::warnings)
