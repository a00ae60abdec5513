# Attacks on the secured loop: als_rogue joins the domain as an attacker
# would (no identity, another CA, a wrong role, forged or tampered
# documents, an expired certificate, a permitted radar that lies);
# security_test.py runs each case in a
# network namespace of its own (root; skipped with the reason otherwise).
find_package(nlohmann_json REQUIRED)
add_executable(als_rogue rogue.cpp)
target_link_libraries(als_rogue PRIVATE als::runtime als::cli nlohmann_json::nlohmann_json als::warnings)

set(_domain 170)  # 170..178
foreach(case hostile-radar no-identity wrong-role foreign-ca forged-permissions refused-documents capture
             undecodable-plan older-grants)
  add_test(NAME security_${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/security_test.py ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${_domain} ${case})
  set_tests_properties(security_${case} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=${ALS_LOOPBACK_URI}" TIMEOUT 180
    SKIP_RETURN_CODE 77 LABELS security FIXTURES_REQUIRED pki)
  math(EXPR _domain "${_domain} + 1")
endforeach()
