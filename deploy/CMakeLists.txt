# Deployment: systemd units, Cyclone DDS XML, example configs, and the
# install target. Tests check the units with systemd-analyze verify and load
# the example configs.
include(GNUInstallDirs)
# The units name the config directory of the configured prefix
# (-DCMAKE_INSTALL_PREFIX=/usr gives /etc/als); files install relative to the
# prefix, so `cmake --install --prefix DIR` stages them under DIR.
set(ALS_CONFIG_DIR "${CMAKE_INSTALL_FULL_SYSCONFDIR}/als")

# Installed units name the installed binaries.
set(ALS_TRACKER_EXE "${CMAKE_INSTALL_FULL_BINDIR}/als-tracker")
set(ALS_SIM_EXE "${CMAKE_INSTALL_FULL_BINDIR}/als-sim")
foreach(unit als-tracker als-sim)
  configure_file(systemd/${unit}.service.in ${CMAKE_CURRENT_BINARY_DIR}/install/${unit}.service @ONLY)
endforeach()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/install/als-tracker.service ${CMAKE_CURRENT_BINARY_DIR}/install/als-sim.service
        DESTINATION lib/systemd/system)
install(FILES config/tracker.toml config/tracker-standby.toml config/sim.toml dds/cyclonedds-two-hosts.xml dds/cyclonedds-loopback.xml
        DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/als)
install(FILES dds/cyclonedds-loopback.xml DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/als RENAME cyclonedds.xml)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The same units naming the build tree's binaries, for systemd-analyze verify.
set(ALS_TRACKER_EXE "$<TARGET_FILE:als-tracker>")
set(ALS_SIM_EXE "$<TARGET_FILE:als-sim>")
foreach(unit als-tracker als-sim)
  configure_file(systemd/${unit}.service.in ${CMAKE_CURRENT_BINARY_DIR}/verify/${unit}.service.in @ONLY)
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/verify/${unit}.service
       INPUT ${CMAKE_CURRENT_BINARY_DIR}/verify/${unit}.service.in)
endforeach()

if(ALS_BUILD_TESTS)
  find_program(SYSTEMD_ANALYZE systemd-analyze)
  if(SYSTEMD_ANALYZE)
    add_test(NAME deploy_units_verify
      COMMAND ${SYSTEMD_ANALYZE} verify ${CMAKE_CURRENT_BINARY_DIR}/verify/als-tracker.service
              ${CMAKE_CURRENT_BINARY_DIR}/verify/als-sim.service)
  endif()
  add_test(NAME deploy_tracker_config_loads
    COMMAND als-tracker --config ${CMAKE_CURRENT_SOURCE_DIR}/config/tracker.toml --print-config)
  add_test(NAME deploy_standby_config_loads
    COMMAND als-tracker --config ${CMAKE_CURRENT_SOURCE_DIR}/config/tracker-standby.toml --print-config)
  add_test(NAME deploy_sim_config_loads
    COMMAND als-sim --config ${CMAKE_CURRENT_SOURCE_DIR}/config/sim.toml --print-config)
endif()
