# als::cli: the command-line conventions every program shares (exit codes,
# --version, usage errors).
find_package(CLI11 REQUIRED)
add_library(als_cli INTERFACE)
add_library(als::cli ALIAS als_cli)
target_include_directories(als_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_cli INTERFACE CLI11::CLI11 als::version)
