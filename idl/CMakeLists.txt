# The wire contract (als.idl through idlc) and the thin C++ layer over the
# Cyclone DDS C API. Nothing here knows the control law.
find_package(CycloneDDS 0.10 REQUIRED)

idlc_generate(TARGET als_wire FILES als.idl WARNINGS no-implicit-extensibility)

add_library(als_dds als_dds/dds.cpp)
add_library(als::dds ALIAS als_dds)
target_include_directories(als_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(als_dds PUBLIC als_wire CycloneDDS::ddsc PRIVATE als::warnings)
