cmake_minimum_required(VERSION 3.25)
project(als VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Ground-station automatic landing system (Roemer 1990)")

option(ALS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ALS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ALS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(ALS_BUILD_FUZZERS "Build the libFuzzer targets (clang); with ALS_BUILD_TESTS off, nothing else that needs DDS" OFF)
set(ALS_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined or thread")
# The maintainer the Debian package names (and its changelog): set yours.
set(ALS_PACKAGE_CONTACT "als developers <als@example.org>" CACHE STRING "The Debian package's Maintainer")
if(ALS_SANITIZE)
  add_compile_options(-fsanitize=${ALS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ALS_SANITIZE})
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# -std=c++20, not gnu++20: together with -ffp-contract=off below, no fused
# multiply-add is formed behind our back, so the daemon, the simulator and the
# study produce the same doubles bit for bit.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_library(als_warnings INTERFACE)
# C++ only: the C that idlc generates is Cyclone's, not ours.
target_compile_options(als_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wdouble-promotion
  $<$<BOOL:${ALS_WARNINGS_AS_ERRORS}>:-Werror>>
  -ffp-contract=off)
add_library(als::warnings ALIAS als_warnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)

add_subdirectory(libals)
if(ALS_BUILD_FUZZERS AND NOT ALS_BUILD_TESTS)
  # libals and the tracker's core (with what it links), instrumented.
  add_subdirectory(idl)
  add_subdirectory(record)
  add_subdirectory(runtime)
  add_subdirectory(services/tracker)
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(cli)
add_subdirectory(tools/als-study)
add_subdirectory(idl)
add_subdirectory(record)
add_subdirectory(runtime)
add_subdirectory(services/tracker)
add_subdirectory(services/als-tracker)
add_subdirectory(services/status)
add_subdirectory(services/als-status)
add_subdirectory(services/console)
add_subdirectory(services/als-console)
add_subdirectory(services/plan)
add_subdirectory(services/als-plan)
add_subdirectory(services/recorder)
add_subdirectory(services/als-record)
add_subdirectory(services/replayer)
add_subdirectory(services/als-replay)
add_subdirectory(sim)

if(ALS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ALS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(ALS_BUILD_FUZZERS)
  add_subdirectory(fuzz)  # in the sanitizer tree: one build serves its tests and the fuzzers
endif()
add_subdirectory(deploy)

# Under a sanitizer (the sanitize presets compile at -O1), the I/O shells
# compile unoptimised: their Boost.Beast servers, DDS loops and recorders
# are where the sanitizer build spends its compile time, and no test measures
# their speed. The algorithms, and everything that instantiates their
# templates (the unit suite, the simulator), stay at -O1: the linker keeps one
# copy of an inline function, and an unoptimised one makes the optimiser's
# tests five times slower.
foreach(_t als_runtime_base als_runtime als_http als_tracker als_status als_console als_record
        als_runtime_tests als_record_tests als_operator_tests)
  if(TARGET ${_t})
    target_compile_options(${_t} PRIVATE $<$<CONFIG:Sanitize>:-O0>)
  endif()
endforeach()

# The Debian package: cpack -G DEB in a build configured with
# -DCMAKE_INSTALL_PREFIX=/usr (scripts/package.sh does both).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME als)
set(CPACK_PACKAGE_VENDOR "als")
set(CPACK_PACKAGE_CONTACT "${ALS_PACKAGE_CONTACT}")
set(CPACK_STRIP_FILES ON)  # the package's binaries stripped (lintian); the build tree keeps its symbols
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
# One program a line (lintian: at most 80 columns).
set(CPACK_PACKAGE_DESCRIPTION "The ground-station automatic landing system of Roemer (1990):
als-tracker, the fixed-rate tracker/controller daemon over Cyclone DDS;
als-sim, the plant simulator for hardware-in-the-loop runs;
als-status, the tracker's status as JSON lines or a live table;
als-plan, an aircraft's approach plan set and applied;
als-console, the live view in a browser (and Foxglove);
als-record and als-replay, recordings of the domain in MCAP, and replays;
als-study, the offline study of the loop (the paper's figures);
als-pki, the DDS Security identities and documents (openssl).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "cyclonedds-tools, openssl")  # openssl: als-pki
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "gnuplot-nox, python3")
configure_file(${PROJECT_SOURCE_DIR}/deploy/debian/conffiles ${PROJECT_BINARY_DIR}/debian/conffiles COPYONLY)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/debian/conffiles)
include(CPack)
