# libFuzzer targets (clang only): the sample checks + AircraftTrack path, the
# tracker's core under several writers, plans and disposes, and the
# configuration parser. `cmake --preset fuzz && cmake --build --preset fuzz`,
# then e.g. build/fuzz/fuzz/fuzz_track fuzz/corpus/track -max_total_time=60.
foreach(target fuzz_track fuzz_tracker_core fuzz_config)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(fuzz_track PRIVATE als::core)
target_link_libraries(fuzz_config PRIVATE als::config)
target_link_libraries(fuzz_tracker_core PRIVATE als::tracker_core)
