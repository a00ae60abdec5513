# The wire contract (als.idl through idlc) and the thin C++ layer over the
# Cyclone DDS C API. Nothing here knows the control law.
find_package(CycloneDDS 0.10 REQUIRED)

idlc_generate(TARGET als_wire_idlc FILES als.idl WARNINGS no-implicit-extensibility)
# idlc_generate's target carries the generated C as interface sources, which
# every linking executable would compile again: build it once instead.
get_target_property(_wire_sources als_wire_idlc INTERFACE_SOURCES)
add_library(als_wire STATIC ${_wire_sources})
add_dependencies(als_wire als_wire_idlc)
target_include_directories(als_wire PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(als_wire PUBLIC CycloneDDS::ddsc)

add_library(als_dds als_dds/dds.cpp)
add_library(als::dds ALIAS als_dds)
target_include_directories(als_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(OpenSSL REQUIRED)
target_link_libraries(als_dds PUBLIC als_wire als::core CycloneDDS::ddsc PRIVATE OpenSSL::Crypto als::warnings)

# The wire types' declarations alone (the generated header, Cyclone's
# headers, no DDS library): for code that reads recorded CDR without a
# participant.
add_library(als_wire_types INTERFACE)
add_library(als::wire_types ALIAS als_wire_types)
add_dependencies(als_wire_types als_wire_idlc)
get_target_property(_dds_includes CycloneDDS::ddsc INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(als_wire_types INTERFACE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}
  ${_dds_includes})
