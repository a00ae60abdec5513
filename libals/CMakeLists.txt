# libals: the paper's blocks, the composed loop, and (separately) the
# configuration layer. als::core is pure: no I/O, no clocks, no threads.
find_package(Boost 1.74 REQUIRED)
add_library(als_core
  src/blocks/parameter_error.cpp
  src/blocks/random.cpp
  src/blocks/aircraft_model.cpp
  src/blocks/alpha_beta_gamma_filter.cpp
  src/blocks/low_pass_filter.cpp
  src/blocks/piddd_controller.cpp
  src/blocks/noise_rejection_filter.cpp
  src/blocks/disturbances.cpp
  src/blocks/lateral_plant.cpp
  src/loop/reference.cpp
  src/loop/ground_controller.cpp
  src/loop/aircraft_track.cpp
  src/loop/radar_faults.cpp
  src/loop/airframe_choice.cpp
  src/loop/airframe_flight.cpp
  src/loop/simulated_aircraft.cpp
  src/loop/closed_loop.cpp
  src/approach/approach_geometry.cpp
  src/approach/approach_guidance.cpp
  src/approach/aircraft_coupler.cpp
  src/approach/approach_aircraft.cpp
  src/approach/approach_flight.cpp
  src/approach/campaign.cpp
  src/airframe/state_space.cpp
  src/airframe/longitudinal_airframe.cpp
  src/airframe/airframe_data.cpp
  src/airframe/coupled_airframe.cpp
  src/airframe/lateral_airframe.cpp
  src/airframe/coupled_lateral_airframe.cpp
  src/atmosphere/dryden_turbulence.cpp
  src/atmosphere/wind_profile.cpp)
add_library(als::core ALIAS als_core)
target_include_directories(als_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Boost.Math (Clopper–Pearson), header-only: nothing for an installed als::core to find.
target_link_libraries(als_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:Boost::headers> als::warnings)
target_compile_features(als_core PUBLIC cxx_std_20)
# The whole project must round the same way in every target (random.hpp).
target_compile_options(als_core PUBLIC -ffp-contract=off)

# Configuration: TOML files and --set overrides onto the Params structs, and
# the effective set as JSON. I/O lives here, not in als::core.
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
add_library(als_config src/config/parameter_table.cpp src/config/config.cpp src/config/track_config.cpp src/config/approach_config.cpp src/io/csv_writer.cpp src/io/approach_csv.cpp
  src/io/text_file.cpp)
target_include_directories(als_config PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
add_library(als::config ALIAS als_config)
target_link_libraries(als_config
  PUBLIC als::core nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus als::warnings)

# What a response is judged by: the step metrics and the paper's cost
# integral (eq 12, 13). The analysis, the sim's summary and the recordings'
# figures all measure with these, so they stand apart from the optimiser.
add_library(als_measures src/analysis/step_metrics.cpp src/analysis/costs.cpp)
add_library(als::measures ALIAS als_measures)
target_link_libraries(als_measures PUBLIC als::core PRIVATE als::warnings)

# Analysis above the blocks: frequency response, optimisation, surfaces,
# calibration and Monte-Carlo campaigns.
add_library(als_analysis src/analysis/linear_loop.cpp
  src/analysis/frequency_response.cpp src/analysis/cost_functions.cpp src/analysis/steepest_descent.cpp
  src/analysis/constrained_optimum.cpp src/analysis/surface.cpp src/analysis/calibration.cpp src/analysis/montecarlo.cpp
  src/analysis/power_spectrum.cpp)
add_library(als::analysis ALIAS als_analysis)
find_package(NLopt REQUIRED)
find_package(Threads REQUIRED)
target_link_libraries(als_analysis PUBLIC als::core als::measures PRIVATE NLopt::nlopt Threads::Threads als::warnings)

# The project version, for --version and the recordings' metadata.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/als/version.hpp @ONLY)
add_library(als_version INTERFACE)
add_library(als::version ALIAS als_version)
target_include_directories(als_version INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)

# The library for other projects: find_package(als) from an installed prefix
# gives als::core, als::config, als::measures and als::analysis.
include(CMakePackageConfigHelpers)
install(TARGETS als_core als_config als_measures als_analysis als_version als_warnings EXPORT alsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/als DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/als/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/als)
install(EXPORT alsTargets NAMESPACE als:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/als)
configure_package_config_file(alsConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/alsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/als)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/alsConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/alsConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/alsConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/als)
foreach(t core config measures analysis version warnings)
  set_target_properties(als_${t} PROPERTIES EXPORT_NAME ${t})
endforeach()
