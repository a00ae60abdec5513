# Recordings with the real programs: als-record beside als-tracker and
# als-sim, read back by Foxglove's MCAP reader and OMG IDL decoder (npm,
# installed into the build tree on first use). keep-up is real time at 256
# aircraft: alone on the machine; the others two at a time.
set(_domain 190)  # 190..199
foreach(case independent kill9 disk-full keep-up replay replay-timed rotate replay-faults airframe previous)
  set(_judge "")
  if(case MATCHES "^(keep-up|replay-timed)$")  # the real-time ones
    set(_judge ${ALS_JUDGED})
  endif()
  add_test(NAME record_${case}
    COMMAND ${_judge} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/record_test.py ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${_domain} ${case})
  set_tests_properties(record_${case} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 300
    LABELS record FIXTURES_REQUIRED pki)
  math(EXPR _domain "${_domain} + 1")
endforeach()
set_tests_properties(record_keep-up PROPERTIES RUN_SERIAL TRUE)
set_tests_properties(record_replay-timed PROPERTIES COST 25)
set_tests_properties(record_kill9 record_rotate PROPERTIES COST 17)
als_paired_flight(record_kill9 record_replay record_replay-faults record_replay-timed record_rotate record_airframe
  record_previous)
