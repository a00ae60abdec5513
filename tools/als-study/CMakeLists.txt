# als-study: the offline study CLI over libals (no DDS).
find_package(CLI11 REQUIRED)
add_executable(als-study main.cpp)
target_link_libraries(als-study PRIVATE als::core als::config als::analysis CLI11::CLI11 als::warnings)
# `als-study reproduce` runs the reproduction driver: from the source tree in
# a build, from share/als once installed.
include(GNUInstallDirs)
target_compile_definitions(als-study PRIVATE
  ALS_REPRODUCE_SOURCE="${PROJECT_SOURCE_DIR}/tools/reproduce/reproduce.py"
  ALS_REPRODUCE_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/als/reproduce.py")
install(FILES ${PROJECT_SOURCE_DIR}/tools/reproduce/reproduce.py DESTINATION ${CMAKE_INSTALL_DATADIR}/als)
install(TARGETS als-study RUNTIME DESTINATION bin)
