# DDS Security (docs/security.md): outsiders, per-role permissions, refused certificates, and the
# wire seen by a raw socket (root), each against its control case; the material is made by
# system/security/usar-security (openssl) into a temporary directory.
usar_gtest(security_dds_test SOURCES secure_dds_test.cpp
  LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 300)
add_dependencies(security_dds_test ${USAR_SERVICE_TARGETS})
if(TARGET cyclone_peer)
  add_dependencies(security_dds_test cyclone_peer)
endif()

# The secure profile's cost beside the plain one (docs/security.md, "Cost"): run by hand,
# `build/bin/security_cost_bench [SECONDS]`; prints a table, asserts nothing.
add_executable(security_cost_bench secure_cost_bench.cpp)
target_link_libraries(security_cost_bench PRIVATE bench_support usar_test_support usar_profile usar_dds)
target_compile_definitions(security_cost_bench PRIVATE USAR_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                       USAR_BENCH_BUILD_DIR="${CMAKE_BINARY_DIR}")
usar_warnings(security_cost_bench)
set_target_properties(security_cost_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(security_cost_bench ${USAR_SERVICE_TARGETS})

usar_gtest(security_config_test SOURCES security_config_test.cpp
  LINK usar_test_support usar_profile usar_dds launcher_lib)

usar_gtest(security_launch_test SOURCES secure_launch_test.cpp
  LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 240)
add_dependencies(security_launch_test ${USAR_SERVICE_TARGETS})

# usar_trials --secure (docs/trials.md, "Secure trials"): one blending trial plain and secure give
# byte-identical CSVs, and an unauthenticated reader gets nothing of the secure one (control: the
# plain one's samples); the secure trial on the test's domain, the plain one on the next; a
# secure run that hits the Fast DDS 2.9.1 handshake stall is made again, up to twice.
usar_next_domain(security_trials_plain_domain)
usar_test(NAME security_trials_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/secure_trials_test.sh ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_BINARY_DIR}/security_trials ${security_trials_plain_domain}
  LABELS trials security open-defect DDS TIMEOUT 300)

# The key filter under DDS Security (docs/topics.md): the packed filter through encrypted discovery,
# the writer filtering encrypted frames, at 3, 250 and 1,000 keys; its control an unfiltered reader.
usar_gtest(security_key_filter_test SOURCES secure_key_filter_test.cpp
  LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 120)

# The outsider of docs/security.md "A peer that never answers its handshake": a secure participant
# with another CA's identity that announces itself for the whole run (security_outsider_test).
add_executable(security_hostile_peer hostile_peer.cpp)
target_link_libraries(security_hostile_peer PRIVATE usar_node usar_profile usar_dds)
set_target_properties(security_hostile_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
usar_warnings(security_hostile_peer)
# usar_launch secure with that outsider on the domain: bounded handshake restarts and a working
# system (44-93 s), the control without the bound (about 25-30 s), and a service's watch that hears
# of the outsider however late the service goes on (about 7-13 s). No longer open-defect (stop 28):
# the bound is per stalled peer (stop 27) and the watch is the participant's listener from its
# creation (stop 28); 10 runs in a row beside security_dds_test (docs/security.md, "A peer that
# never answers its handshake", "Open"). Still open there: an intervention service that once hung
# at its stop (not reproduced; the launcher now logs its threads before the kill), restart cycles
# of ~37 s under heavy load, and a waypoint goal that can lie behind a structure (1 of 15 runs).
usar_gtest(security_outsider_test SOURCES secure_outsider_test.cpp
  LINK usar_scripted_operator usar_profile usar_dds DDS TIMEOUT 400 LABELS security)
add_dependencies(security_outsider_test security_hostile_peer ${USAR_SERVICE_TARGETS})

# The secure tests that start secure services do not run beside each other: each one's
# participants handshake with many at once, and Fast DDS 2.9.1's stall (docs/security.md, "Open:
# secure participants that never converge") came more often with two such tests side by side
# (measured there); other tests still run beside them.
set_tests_properties(security_dds_test security_outsider_test security_launch_test security_key_filter_test
  PROPERTIES RESOURCE_LOCK dds_security)
