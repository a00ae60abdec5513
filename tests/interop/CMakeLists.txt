# A radar adapter deployed before the contract grew: Cyclone DDS's C API and
# idlc's types from previous/als.idl (the contract before the lateral axis's
# topics, kept as it was published), against the new tracker.
find_package(CycloneDDS 0.10 REQUIRED)
idlc_generate(TARGET als_previous_idlc FILES previous/als.idl WARNINGS no-implicit-extensibility)
add_executable(previous_idl_radar previous_idl_radar.cpp)
target_link_libraries(previous_idl_radar PRIVATE als_previous_idlc als::core CycloneDDS::ddsc)
add_test(NAME dds_previous_idl_radar
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/interop_test.py ${PROJECT_BINARY_DIR} 122 previous-cyclone)
set_tests_properties(dds_previous_idl_radar PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 120
  LABELS interop)

# Interoperability with another DDS vendor: a Fast DDS peer built by
# fastddsgen from the previous als.idl too (a peer of another vendor deployed
# before the lateral axis). Optional: built when Fast DDS and fastddsgen exist.
find_package(fastrtps QUIET)
find_package(fastcdr QUIET)
find_program(FASTDDSGEN fastddsgen)
if(NOT fastrtps_FOUND OR NOT fastcdr_FOUND OR NOT FASTDDSGEN)
  message(STATUS "Fast DDS or fastddsgen not found: the cross-vendor test is not built")
  return()
endif()

set(_gen ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
add_custom_command(
  OUTPUT ${_gen}/als.cxx ${_gen}/alsPubSubTypes.cxx ${_gen}/als.h ${_gen}/alsPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND ${FASTDDSGEN} -replace -d ${_gen} ${CMAKE_CURRENT_SOURCE_DIR}/previous/als.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/previous/als.idl
  COMMENT "fastddsgen tests/interop/previous/als.idl")
add_executable(fastdds_peer fastdds_peer.cpp ${_gen}/als.cxx ${_gen}/alsPubSubTypes.cxx)
target_include_directories(fastdds_peer PRIVATE ${_gen})
target_link_libraries(fastdds_peer PRIVATE als::core fastrtps fastcdr)

add_test(NAME dds_interop_fastdds
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/interop_test.py ${PROJECT_BINARY_DIR} 120)
set_tests_properties(dds_interop_fastdds PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 120
  LABELS interop)
# The same, secured on both sides (Fast DDS's builtin security plugins, the
# build tree's PKI).
add_test(NAME dds_interop_fastdds_secured
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/interop_test.py ${PROJECT_BINARY_DIR} 121 secured)
set_tests_properties(dds_interop_fastdds_secured PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}"
  TIMEOUT 120 LABELS interop FIXTURES_REQUIRED pki)
