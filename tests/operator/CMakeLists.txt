# The operator's seat with the real clients: Prometheus (Debian's
# prometheus), headless Chromium (chromium, chromium-driver,
# python3-selenium), the Foxglove reference client (npm, installed into the
# build tree on first use), als-plan, and hostile HTTP clients. Real time:
# two at a time after the CPU-heavy tests; the console under load alone.
set(_domain 180)  # 180..187
foreach(case prometheus browser browser-approach foxglove plan plan-sequence abuse console-load)
  add_test(NAME operator_${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/operator_test.py ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${_domain} ${case})
  set_tests_properties(operator_${case} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 300
    RUN_SERIAL TRUE LABELS operator FIXTURES_REQUIRED pki)
  math(EXPR _domain "${_domain} + 1")
endforeach()
set_tests_properties(operator_abuse operator_plan-sequence operator_plan PROPERTIES COST 30)
set_tests_properties(operator_foxglove operator_browser-approach operator_prometheus PROPERTIES COST 17)
# operator_abuse flies alone: it judges every command late by the attack on
# the endpoints, and a second flight beside it delayed a sample past its
# deadline with no stall of the machine to blame (one coasting command).
als_paired_flight(operator_prometheus operator_browser operator_browser-approach operator_foxglove operator_plan
  operator_plan-sequence)
set_tests_properties(operator_abuse PROPERTIES DEPENDS "${ALS_COMPUTE_TESTS}")
# The console's and the tracker's endpoint threads under TSan too.
set_tests_properties(operator_foxglove PROPERTIES LABELS "operator;threads")
