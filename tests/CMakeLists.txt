find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per component, one executable for the suite.
add_executable(als_tests
  random_test.cpp
  aircraft_model_test.cpp
  alpha_beta_gamma_filter_test.cpp
  piddd_controller_test.cpp
  noise_rejection_filter_test.cpp
  disturbances_test.cpp
  ground_controller_test.cpp
  aircraft_track_test.cpp
  radar_faults_test.cpp
  closed_loop_test.cpp
  step_metrics_test.cpp
  frequency_response_test.cpp
  optimization_test.cpp
  constrained_optimum_test.cpp
  surface_test.cpp
  lanes_test.cpp
  calibration_test.cpp
  config_test.cpp
  approach_test.cpp
  airframe_test.cpp
  dryden_turbulence_test.cpp
  lateral_test.cpp)
target_link_libraries(als_tests PRIVATE als::core als::config als::analysis GTest::gtest_main als::warnings)
gtest_discover_tests(als_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_executable(als_runtime_tests runtime_test.cpp)
target_link_libraries(als_runtime_tests PRIVATE als::runtime als::tracker als::status GTest::gtest_main als::warnings)
gtest_discover_tests(als_runtime_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The tracker's core alone: no DDS library or header, no wire types, on its
# compile or link line (core_alone_check.py reads them from the build).
add_executable(als_core_tests tracker_core_test.cpp)
set_target_properties(als_core_tests PROPERTIES UNITY_BUILD OFF)
target_link_libraries(als_core_tests PRIVATE als::tracker_core GTest::gtest_main als::warnings)
gtest_discover_tests(als_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
add_test(NAME core_builds_alone
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/core_alone_check.py ${PROJECT_BINARY_DIR})
set_tests_properties(core_builds_alone PROPERTIES LABELS unit)

add_executable(als_record_tests record_test.cpp)
target_link_libraries(als_record_tests PRIVATE als::record GTest::gtest_main als::warnings)
gtest_discover_tests(als_record_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_executable(als_operator_tests operator_endpoints_test.cpp)
target_link_libraries(als_operator_tests PRIVATE als::console GTest::gtest_main als::warnings)
gtest_discover_tests(als_operator_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The CLI end to end: a CSV reproduced by an independent implementation of
# model.md, and the analytic open-loop step.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
# The paper reproduced: every figure as PNG and SVG, and the report.
find_program(GNUPLOT gnuplot)
if(GNUPLOT)
  add_test(NAME reproduce_paper
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_test.py $<TARGET_FILE:als-study>
          ${PROJECT_SOURCE_DIR}/docs/reproduction)
  set_tests_properties(reproduce_paper PROPERTIES TIMEOUT 300 LABELS reproduce)
endif()

add_test(NAME study_cli_reproduces_model
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/independent_model.py $<TARGET_FILE:als-study>)
set_tests_properties(study_cli_reproduces_model PROPERTIES LABELS unit)
# The aircraft and the air of `als-study aircraft` and `als-study turbulence`,
# recomputed by numpy and scipy (Debian's python3-numpy, python3-scipy).
add_test(NAME study_airframe_check
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/airframe_check.py $<TARGET_FILE:als-study>)
add_test(NAME study_dryden_check
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dryden_check.py $<TARGET_FILE:als-study>
          ${CMAKE_CURRENT_BINARY_DIR}/dryden_check)
# The 747's shipped file is every program's: the study's commands read its
# approach and campaign tables as the tracker and the simulator do.
add_test(NAME study_b747-config-bode
  COMMAND $<TARGET_FILE:als-study> bode --config ${PROJECT_SOURCE_DIR}/deploy/config/b747-approach.toml --points 10)
add_test(NAME study_b747-config-optimize
  COMMAND $<TARGET_FILE:als-study> optimize --config ${PROJECT_SOURCE_DIR}/deploy/config/b747-approach.toml
          --method constrained --cost approach --approach-runs 2 --max-iterations 2 --vars k0)
set_tests_properties(study_airframe_check study_dryden_check study_b747-config-bode study_b747-config-optimize
  PROPERTIES LABELS unit)

# The loop over DDS: tracker and sim as processes on loopback, each case on
# its own domain, Cyclone confined to lo by the project's XML, every
# program secured with the build tree's throw-away PKI (fixture pki,
# deploy/CMakeLists.txt).
# Labels: dds (lockstep: the same result however slow the machine), realtime
# (timing tests), threads (the cases the TSan run takes).
set(ALS_LOOPBACK_URI "file://${PROJECT_SOURCE_DIR}/deploy/dds/cyclonedds-loopback.xml")
# The timing tests run under hostwatch.py: a run that fails while the
# hypervisor held a CPU (steal time) is void and flown again, at most three
# times; a failure on a host that left the CPUs alone fails at once.
set(ALS_JUDGED ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostwatch.py --)
# The tightest of them (a take-over within one command, a coast on a deadline)
# also run under quiet.py: the test command's background compile stops
# while they run.
set(ALS_QUIET ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/quiet.py --)
add_test(NAME hostwatch COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostwatch_test.py)
set_tests_properties(hostwatch PROPERTIES LABELS unit)
set(_domain 101)  # 101..110 (daemon-survives names 111 in a reload); two_hosts 112, spin 114, shared-memory 115, 116..119 below, interop 120, docs 132..134 and 200..217, process faults 140..142
foreach(case lockstep-equals-study multi-aircraft rejects-nonfinite coasts-when-late faults-accounted unknown-and-retired
             realtime sigterm lockstep-stalled daemon-survives)
  set(_judge "")
  if(case STREQUAL "realtime")
    set(_judge ${ALS_JUDGED})
  elseif(case STREQUAL "coasts-when-late")
    set(_judge ${ALS_QUIET} ${ALS_JUDGED})
  endif()
  add_test(NAME dds_${case}
    COMMAND ${_judge} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds/loop_test.py ${PROJECT_BINARY_DIR} ${_domain} ${case})
  set_tests_properties(dds_${case} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 300
    FIXTURES_REQUIRED pki)
  math(EXPR _domain "${_domain} + 1")
endforeach()
# Lockstep under faults a run did not choose: 50 fault seeds, outages of
# every length, a simulator that dies; the glide scenario's runway. Domains 116..119.
set(_domain 116)
foreach(case fault-seeds outages writer-gone glide-ground)
  add_test(NAME dds_${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds/loop_test.py ${PROJECT_BINARY_DIR} ${_domain} ${case})
  set_tests_properties(dds_${case} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 300
    FIXTURES_REQUIRED pki LABELS dds)
  math(EXPR _domain "${_domain} + 1")
endforeach()
# Under a sanitizer (several times slower) 5 of the seeds: every fault still on.
if(ALS_SANITIZE)
  set_property(TEST dds_fault-seeds APPEND PROPERTY ENVIRONMENT "ALS_FAULT_SEEDS=5")
endif()
# The command blocks of the README and of docs/, run as written
# (tests/docs_examples_test.py): the README's on domains 132..134, the
# guides' on 200..217.
add_test(NAME docs_readme-examples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_examples_test.py ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} 132 readme)
add_test(NAME docs_guide-examples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_examples_test.py ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} 200 guides)
set_tests_properties(docs_readme-examples docs_guide-examples PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}"
  TIMEOUT 600 FIXTURES_REQUIRED pki LABELS dds)
# The 747 and its inner loops in lockstep, against the offline study (domain 122).
add_test(NAME dds_airframe-equals-study
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds/loop_test.py ${PROJECT_BINARY_DIR} 122 airframe-equals-study)
set_tests_properties(dds_airframe-equals-study PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 300
  FIXTURES_REQUIRED pki LABELS dds)
# Many aircraft at once, on a domain of its own.
add_test(NAME dds_many-aircraft
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds/loop_test.py ${PROJECT_BINARY_DIR} 130 many-aircraft)
set_tests_properties(dds_many-aircraft PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 300
  FIXTURES_REQUIRED pki LABELS dds)
set_tests_properties(dds_lockstep-equals-study dds_multi-aircraft dds_rejects-nonfinite dds_faults-accounted
  dds_unknown-and-retired dds_sigterm dds_lockstep-stalled dds_daemon-survives PROPERTIES LABELS dds)
set_tests_properties(dds_multi-aircraft dds_faults-accounted dds_sigterm PROPERTIES LABELS "dds;threads")
set_tests_properties(dds_realtime dds_coasts-when-late PROPERTIES LABELS realtime)
# Timing-sensitive: alone on the machine, not beside the CPU-heavy tests.
# dds_lockstep-stalled loads both cores on purpose: alone too.
set_tests_properties(dds_realtime dds_coasts-when-late dds_faults-accounted dds_unknown-and-retired
  dds_lockstep-stalled PROPERTIES RUN_SERIAL TRUE)

# The predictive spin (realtime.spin_s) in real time, on a domain of its own.
add_test(NAME dds_spin
  COMMAND ${ALS_JUDGED} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds/loop_test.py ${PROJECT_BINARY_DIR} 114 spin)
set_tests_properties(dds_spin PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 120
  FIXTURES_REQUIRED pki LABELS realtime RUN_SERIAL TRUE)

# The lockstep loop over Cyclone's shared-memory transport (iceoryx): one
# iox-roudi per machine, so one such test at a time.
add_test(NAME dds_shared-memory
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds/loop_test.py ${PROJECT_BINARY_DIR} 115 shared-memory)
set_tests_properties(dds_shared-memory PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 300
  FIXTURES_REQUIRED pki LABELS dds RESOURCE_LOCK iceoryx SKIP_RETURN_CODE 77)

# Process faults in real time (kill -9 of tracker, sim, primary tracker):
# the tracker's and the primary's alone, the sim's two at a time (below).
set(_domain 140)
foreach(case kill-tracker kill-sim hot-standby)
  set(_quiet "")
  if(case STREQUAL "hot-standby")  # a take-over within one command
    set(_quiet ${ALS_QUIET})
  endif()
  add_test(NAME dds_${case}
    COMMAND ${_quiet} ${ALS_JUDGED} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds/process_faults_test.py ${PROJECT_BINARY_DIR} ${_domain} ${case})
  set_tests_properties(dds_${case} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 120 RUN_SERIAL TRUE
    LABELS realtime FIXTURES_REQUIRED pki)
  math(EXPR _domain "${_domain} + 1")
endforeach()

# Approaches over DDS: a lockstep campaign equal to the offline one, and the
# tilt of an aircraft whose tracker dies (real time: alone).
set(_domain 150)
foreach(case lockstep-campaign tilt profile-mismatch airframe-campaign airframe-realtime lateral-campaign
        lateral-realtime)
  set(_judge "")
  if(case MATCHES "^(tilt|airframe-realtime|lateral-realtime)$")
    set(_judge ${ALS_JUDGED})
  endif()
  add_test(NAME dds_approach-${case}
    COMMAND ${_judge} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds/approach_test.py ${PROJECT_BINARY_DIR} ${_domain} ${case})
  set_tests_properties(dds_approach-${case} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 600
    FIXTURES_REQUIRED pki)
  math(EXPR _domain "${_domain} + 1")
endforeach()
set_tests_properties(dds_approach-lockstep-campaign dds_approach-profile-mismatch dds_approach-airframe-campaign
  dds_approach-lateral-campaign PROPERTIES LABELS dds)
# Under a sanitizer, waves of 8: every path (a second wave on retired tracks) in a third of the runs.
if(ALS_SANITIZE)
  set_property(TEST dds_approach-lockstep-campaign APPEND PROPERTY ENVIRONMENT "ALS_CAMPAIGN_WAVE=8")
endif()
set_tests_properties(dds_approach-tilt dds_approach-airframe-realtime dds_approach-lateral-realtime
  PROPERTIES LABELS realtime RUN_SERIAL TRUE)

# The real-time tests fly after the CPU-heavy ones. Those that leave the
# CPUs idle (a flight uses 5–10 % of the 2 cores) fly two at a time, once
# every CPU-heavy test of this folder has ended (als_paired_flight); the
# heaviest and the tightest fly alone (RUN_SERIAL).
get_property(_defined DIRECTORY PROPERTY TESTS)
# (deploy_install_layout, defined later, builds and packages: CPU-heavy too.)
set(ALS_COMPUTE_TESTS deploy_install_layout)
foreach(_t ${_defined})
  get_test_property(${_t} LABELS _labels)
  get_test_property(${_t} RUN_SERIAL _serial)
  if(NOT _labels MATCHES "realtime" AND NOT _serial)
    list(APPEND ALS_COMPUTE_TESTS ${_t})
  endif()
endforeach()
function(als_paired_flight)
  set_tests_properties(${ARGN} PROPERTIES RUN_SERIAL FALSE DEPENDS "${ALS_COMPUTE_TESTS}")
endfunction()
# The longest first, so two at a time pack well (ctest starts the highest
# COST first; on a fresh tree it has no measured costs). Seconds on 2 cores.
set_tests_properties(dds_approach-lockstep-campaign PROPERTIES COST 38)
set_tests_properties(dds_fault-seeds PROPERTIES COST 35)
set_tests_properties(dds_realtime PROPERTIES COST 25)
set_tests_properties(dds_many-aircraft dds_approach-tilt PROPERTIES COST 15)
set_tests_properties(docs_guide-examples PROPERTIES COST 45)
set_tests_properties(docs_readme-examples dds_lockstep-equals-study PROPERTIES COST 12)
als_paired_flight(dds_realtime dds_approach-tilt dds_approach-airframe-realtime dds_approach-lateral-realtime dds_spin
  dds_kill-sim)

add_subdirectory(interop)
add_subdirectory(security)
add_subdirectory(operator)
add_subdirectory(record)

# Two hosts: two network namespaces joined by a veth pair (root; skipped
# with the reason where namespaces cannot be made).
add_test(NAME dds_two_hosts
  COMMAND ${ALS_JUDGED} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds/two_hosts_test.py ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} 112)
set_tests_properties(dds_two_hosts PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS realtime FIXTURES_REQUIRED pki)
als_paired_flight(dds_two_hosts)
# A fleet: three hosts (namespaces on a bridge), two shards, each with its
# primary and its standby; a primary killed.
add_test(NAME dds_fleet
  COMMAND ${ALS_QUIET} ${ALS_JUDGED} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds/fleet_test.py ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} 131)
set_tests_properties(dds_fleet PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE LABELS realtime
  FIXTURES_REQUIRED pki)
