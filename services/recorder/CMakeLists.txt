# The recorder and the readers of recordings: DDS's serialized samples into
# MCAP (als::record), info, CSV export and recovery; als-record is its main.
add_library(als_recorder src/recorder.cpp)
add_library(als::recorder ALIAS als_recorder)
target_include_directories(als_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_recorder PUBLIC als::record als::runtime als::cli PRIVATE als::version als::warnings)
