# libFuzzer targets (clang only): the sample checks + AircraftTrack path, the
# tracker's core under several writers, plans and disposes, the
# configuration parser, and the recordings' MCAP reader and CDR decoder.
# `cmake --preset fuzz && cmake --build --preset fuzz`, then e.g. build/fuzz/fuzz/fuzz_track fuzz/corpus/track -max_total_time=60.
foreach(target fuzz_track fuzz_tracker_core fuzz_config fuzz_mcap)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# In a tree of its own (preset fuzz) every unit is instrumented for the
# fuzzers' coverage; in the sanitizer tree that also runs the tests (preset
# asan) only the libraries the fuzzers drive, so the rest compiles and runs
# as the tests need it.
if(ALS_BUILD_TESTS)
  foreach(lib als_core als_config als_tracker_core als_record)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()
target_link_libraries(fuzz_track PRIVATE als::core)
target_link_libraries(fuzz_config PRIVATE als::config)
target_link_libraries(fuzz_tracker_core PRIVATE als::tracker_core)
target_link_libraries(fuzz_mcap PRIVATE als::record)
