# als::record: recordings. An MCAP writer and reader exact to the
# specification (zstd chunks, zlib's CRC32), and the wire types in CDR with
# als.idl as the embedded schema. No DDS library: the recorder and the
# replayer add DDS, the offline study reads recordings without it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)

file(READ ${PROJECT_SOURCE_DIR}/idl/als.idl ALS_WIRE_IDL)
configure_file(wire_idl.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/wire_idl.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/als.idl)

add_library(als_record src/mcap_writer.cpp src/mcap_reader.cpp src/wire_cdr.cpp src/csv.cpp src/approach.cpp src/sequence_gaps.cpp ${CMAKE_CURRENT_BINARY_DIR}/wire_idl.cpp)
add_library(als::record ALIAS als_record)
target_include_directories(als_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(als_record PUBLIC als::wire_types als::core PRIVATE als::measures PkgConfig::ZSTD ZLIB::ZLIB
  als::warnings)
