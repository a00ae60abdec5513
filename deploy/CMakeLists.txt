# Deployment: systemd units, Cyclone DDS XML, example configs, man pages and
# the install target; the Debian package. Tests check the units with
# systemd-analyze verify, load the example configs, install into a scratch
# root and build the package.

# The unit directory from systemd's pkg-config (Debian 12: /lib/systemd/system).
find_package(PkgConfig REQUIRED)
pkg_get_variable(ALS_SYSTEMD_UNITDIR systemd systemdsystemunitdir)
if(NOT ALS_SYSTEMD_UNITDIR)
  set(ALS_SYSTEMD_UNITDIR "/lib/systemd/system")
endif()
# Configuration and units depend on the prefix given at install time.
install(CODE "
  set(ALS_DEPLOY_SOURCE \"${CMAKE_CURRENT_SOURCE_DIR}\")
  set(ALS_DEPLOY_BINARY \"${CMAKE_CURRENT_BINARY_DIR}\")
  set(ALS_SYSTEMD_UNITDIR \"${ALS_SYSTEMD_UNITDIR}\")
  set(ALS_DOC_SUBDIR \"${CMAKE_INSTALL_DOCDIR}\")
  include(\"${CMAKE_CURRENT_SOURCE_DIR}/install_layout.cmake\")")
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md ${PROJECT_SOURCE_DIR}/LICENSE
        ${CMAKE_CURRENT_SOURCE_DIR}/debian/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Debian's changelog of this native package (the history is CHANGELOG.md).
string(TIMESTAMP _changelog_date "%a, %d %b %Y %H:%M:%S +0000" UTC)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/debian/changelog
  "als (${PROJECT_VERSION}) unstable; urgency=medium\n\n"
  "  * Release ${PROJECT_VERSION}: see /usr/share/doc/als/CHANGELOG.md.\n\n"
  " -- ${ALS_PACKAGE_CONTACT}  ${_changelog_date}\n")
find_program(GZIP gzip REQUIRED)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/debian/changelog.gz
  COMMAND ${GZIP} -9nf -k ${CMAKE_CURRENT_BINARY_DIR}/debian/changelog
  DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/debian/changelog COMMENT "gzip the Debian changelog")
add_custom_target(als_debian_changelog ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/debian/changelog.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/debian/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs
        PATTERN "reproduction" EXCLUDE)

# The PKI tool: CAs, identities, signed governance and permissions (openssl),
# in the build tree as bin/als-pki.
set(ALS_PKI ${PROJECT_BINARY_DIR}/bin/als-pki)
configure_file(pki/als-pki.in ${ALS_PKI} @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
install(PROGRAMS ${ALS_PKI} DESTINATION ${CMAKE_INSTALL_BINDIR})
if(ALS_BUILD_TESTS)
  # The tests' throw-away PKI in the build tree, made once (fixture pki).
  add_test(NAME pki_build_tree COMMAND ${ALS_PKI} ensure ${PROJECT_BINARY_DIR}/pki)
  set_tests_properties(pki_build_tree PROPERTIES FIXTURES_SETUP pki LABELS deploy)
endif()

# Man pages from the programs' own --help and --version.
find_program(HELP2MAN help2man)
if(HELP2MAN)
  set(_pages)
  # What each program is, for the page's NAME line (whatis, apropos).
  set(_what_als-tracker "the fixed-rate tracker and controller daemon over DDS")
  set(_what_als-sim "the plant simulator for hardware-in-the-loop runs")
  set(_what_als-status "the tracker's status as JSON lines or a live table")
  set(_what_als-study "the offline study of the landing loop")
  set(_what_als-pki "make the DDS Security identities and documents")
  set(_what_als-console "the live view of the approaches in a browser")
  set(_what_als-plan "set an aircraft's approach plan and wait until it applies")
  set(_what_als-record "record the DDS domain into MCAP; inspect, export, recover")
  set(_what_als-replay "replay a recording into a tracker and compare its commands")
  foreach(prog als-tracker als-sim als-status als-study als-pki als-console als-plan als-record als-replay)
    set(_page ${CMAKE_CURRENT_BINARY_DIR}/man/${prog}.1)
    if(prog STREQUAL "als-pki")
      set(_exe ${ALS_PKI})
      set(_dep ${CMAKE_CURRENT_SOURCE_DIR}/pki/als-pki.in)
    else()
      set(_exe $<TARGET_FILE:${prog}>)
      set(_dep ${prog})
    endif()
    add_custom_command(OUTPUT ${_page} ${_page}.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/man
      COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section 1 --source "als ${PROJECT_VERSION}"
              --name "${_what_${prog}}" --output ${_page} ${_exe}
      COMMAND ${GZIP} -9nf -k ${_page}
      DEPENDS ${_dep}
      COMMENT "help2man ${prog}" VERBATIM)
    list(APPEND _pages ${_page})
    list(APPEND _gz_pages ${_page}.gz)
  endforeach()
  add_custom_target(als_man_pages ALL DEPENDS ${_pages})
  install(FILES ${_gz_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man not found: the man pages are not built (apt-get install help2man)")
endif()

# The same units naming the build tree's binaries, for systemd-analyze verify.
set(ALS_CONFIG_DIR "${CMAKE_INSTALL_FULL_SYSCONFDIR}/als")
set(ALS_TRACKER_EXE "$<TARGET_FILE:als-tracker>")
set(ALS_SIM_EXE "$<TARGET_FILE:als-sim>")
set(ALS_CONSOLE_EXE "$<TARGET_FILE:als-console>")
set(ALS_RECORD_EXE "$<TARGET_FILE:als-record>")
foreach(unit als-tracker als-sim als-console als-record)
  configure_file(systemd/${unit}.service.in ${CMAKE_CURRENT_BINARY_DIR}/verify/${unit}.service.in @ONLY)
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/verify/${unit}.service
       INPUT ${CMAKE_CURRENT_BINARY_DIR}/verify/${unit}.service.in)
endforeach()

find_package(Python3 COMPONENTS Interpreter)
if(ALS_BUILD_TESTS)
  find_program(SYSTEMD_ANALYZE systemd-analyze)
  if(SYSTEMD_ANALYZE)
    add_test(NAME deploy_units_verify
      COMMAND ${SYSTEMD_ANALYZE} verify ${CMAKE_CURRENT_BINARY_DIR}/verify/als-tracker.service
              ${CMAKE_CURRENT_BINARY_DIR}/verify/als-sim.service ${CMAKE_CURRENT_BINARY_DIR}/verify/als-console.service
              ${CMAKE_CURRENT_BINARY_DIR}/verify/als-record.service)
    set_tests_properties(deploy_units_verify PROPERTIES LABELS deploy)
  endif()
  foreach(cfg tracker tracker-standby)
    add_test(NAME deploy_${cfg}_config_loads
      COMMAND als-tracker --config ${CMAKE_CURRENT_SOURCE_DIR}/config/${cfg}.toml --print-config)
  endforeach()
  add_test(NAME deploy_sim_config_loads
    COMMAND als-sim --config ${CMAKE_CURRENT_SOURCE_DIR}/config/sim.toml --print-config)
  # --print-config's output loads back with --config, for every program that has one.
  add_test(NAME deploy_print_config_round_trip
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/print_config_round_trip.py
            $<TARGET_FILE:als-tracker> $<TARGET_FILE:als-sim> $<TARGET_FILE:als-study>
            ${CMAKE_CURRENT_SOURCE_DIR}/config)
  # cmake --install --prefix /usr into a scratch DESTDIR, the .deb, --version
  # and man pages, and find_package(als) from the installed prefix.
  add_test(NAME deploy_install_layout
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  # Under systemd the log goes to journald with its priorities (a private
  # journald in a mount namespace; skipped where one cannot be made).
  add_test(NAME deploy_journald_priorities
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/journald_test.sh $<TARGET_FILE:als-tracker> ${PROJECT_BINARY_DIR}/pki)
  set_tests_properties(deploy_journald_priorities PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60 FIXTURES_REQUIRED pki
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/dds/cyclonedds-loopback.xml")
  set_tests_properties(deploy_tracker_config_loads deploy_tracker-standby_config_loads deploy_sim_config_loads
    deploy_print_config_round_trip deploy_install_layout deploy_journald_priorities PROPERTIES LABELS deploy)
  set_tests_properties(deploy_install_layout PROPERTIES TIMEOUT 900)  # CPU-heavy: the flights wait for it
endif()
