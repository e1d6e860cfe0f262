# Cross-service tests: real processes over DDS on an isolated domain per test,
# interoperability with a second DDS vendor, architecture and documentation checks.
add_library(usar_test_support STATIC support/process.cpp support/proc_table.cpp)
target_include_directories(usar_test_support PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(usar_test_support PUBLIC usar_process bench_support GTest::gtest)
usar_warnings(usar_test_support)
# The scripted operator of the fault injection and the soak (the bridge's operator API over DDS).
add_library(usar_scripted_operator STATIC support/scripted_operator.cpp)
target_link_libraries(usar_scripted_operator PUBLIC usar_test_support usar_dds)
usar_warnings(usar_scripted_operator)

# Every test that spawns services needs them built first.
set(USAR_SERVICE_TARGETS usar_sim usar_controller usar_intervention usar_bridge usar_launch usar_config)

usar_gtest(integration_walking_skeleton_test
  SOURCES integration/walking_skeleton_test.cpp
  LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 120)
add_dependencies(integration_walking_skeleton_test ${USAR_SERVICE_TARGETS})

usar_gtest(integration_launcher_test
  SOURCES integration/launcher_test.cpp
  LINK usar_scripted_operator usar_profile usar_dds DDS TIMEOUT 400)
add_dependencies(integration_launcher_test ${USAR_SERVICE_TARGETS})

# The bridge holds a forward until the controller's reader matched (issue 21, "replies that always arrive").
usar_gtest(integration_controller_route_test
  SOURCES integration/controller_route_test.cpp
  LINK usar_scripted_operator usar_profile usar_dds DDS TIMEOUT 120)
add_dependencies(integration_controller_route_test usar_bridge)

add_subdirectory(soak)

add_subdirectory(js)

usar_gtest(integration_operator_api_test
  SOURCES integration/operator_api_test.cpp
  LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 120)
add_dependencies(integration_operator_api_test ${USAR_SERVICE_TARGETS})

usar_gtest(deploy_compose_test SOURCES deploy/compose_test.cpp LINK usar_test_support launcher_lib yaml-cpp)
# The built runtime image in a container (seconds): no toolchain, its programs, user usar. Skipped
# (77) without an engine or image; ./usar deploy-test (minutes) is the end-to-end check.
usar_test(NAME deploy_image_test COMMAND bash ${CMAKE_SOURCE_DIR}/docker/image-check.sh LABELS deploy TIMEOUT 120)
set_tests_properties(deploy_image_test PROPERTIES SKIP_RETURN_CODE 77)

usar_gtest(integration_merged_map_seq_test
  SOURCES integration/merged_map_seq_test.cpp
  LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 120)
add_dependencies(integration_merged_map_seq_test ${USAR_SERVICE_TARGETS})

# Durable mission data: kill -9 at random moments, missions per world (issue 21).
usar_gtest(integration_durable_test
  SOURCES integration/durable_test.cpp
  LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 240)
add_dependencies(integration_durable_test ${USAR_SERVICE_TARGETS})

usar_gtest(integration_intervention_test
  SOURCES integration/intervention_test.cpp
  LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 240)
add_dependencies(integration_intervention_test ${USAR_SERVICE_TARGETS})

# Three autonomous controllers explore a generated world in the real sim (lockstep);
# coverage and wedging measured on ground truth by the test.
usar_gtest(integration_controller_explore_test
  SOURCES integration/controller_explore_test.cpp
  LINK usar_test_support usar_profile usar_dds sim_core DDS TIMEOUT 400)
add_dependencies(integration_controller_explore_test ${USAR_SERVICE_TARGETS})

usar_gtest(docs_topics_test SOURCES docs/topics_doc_test.cpp LINK usar_dds usar_test_support)
usar_gtest(architecture_test SOURCES architecture/architecture_test.cpp LINK usar_test_support)

# An external operator tool written against the IDL and Fast DDS's own API only (issue 21, item 8).
add_executable(fastdds_operator_peer interop/fastdds_operator_peer.cpp)
target_link_libraries(fastdds_operator_peer PRIVATE usar_idl)
set_target_properties(fastdds_operator_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
usar_warnings(fastdds_operator_peer)
usar_gtest(interop_fastdds_operator_test SOURCES interop/fastdds_operator_test.cpp
  LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 180)
add_dependencies(interop_fastdds_operator_test fastdds_operator_peer ${USAR_SERVICE_TARGETS})

# Cyclone DDS interoperability: a C program whose types come from the same idl/ via idlc.
find_package(CycloneDDS QUIET)
if(CycloneDDS_FOUND)
  idlc_generate(TARGET usar_cyclone_types
    FILES ${CMAKE_SOURCE_DIR}/idl/ros2/builtin_interfaces.idl
          ${CMAKE_SOURCE_DIR}/idl/usar_msgs/common.idl
          ${CMAKE_SOURCE_DIR}/idl/usar_msgs/control.idl
          ${CMAKE_SOURCE_DIR}/idl/usar_msgs/victims.idl
          ${CMAKE_SOURCE_DIR}/idl/usar_msgs/operator.idl
    INCLUDES ${CMAKE_SOURCE_DIR}/idl/ros2 ${CMAKE_SOURCE_DIR}/idl/usar_msgs
    FEATURES case-sensitive)
  add_executable(cyclone_peer interop/cyclone_peer.c)
  target_link_libraries(cyclone_peer PRIVATE usar_cyclone_types CycloneDDS::ddsc m)
  set_target_properties(cyclone_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  usar_gtest(interop_cyclone_test SOURCES interop/cyclone_interop_test.cpp
    LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 120)
  add_dependencies(interop_cyclone_test cyclone_peer ${USAR_SERVICE_TARGETS})
else()
  message(WARNING "Cyclone DDS not found (apt-get install cyclonedds-dev cyclonedds-tools): interop tests are not built")
  usar_test(NAME interop_cyclone_test COMMAND ${CMAKE_COMMAND} -E false)
endif()

add_subdirectory(security)

# Trials (issue 8): the simulated operator never reads ground truth; the quick
# study runs end to end (worlds, lockstep trials, operator, metrics, report); the study digest.
usar_gtest(integration_operator_truth_test
  SOURCES integration/operator_truth_test.cpp
  LINK usar_test_support usar_dds DDS TIMEOUT 60)
target_compile_definitions(integration_operator_truth_test PRIVATE USAR_TRIALS_CONFIG_DIR="${CMAKE_SOURCE_DIR}/trials/config")
add_dependencies(integration_operator_truth_test usar_operator)

usar_next_domain(trials_domain_a)
usar_next_domain(trials_domain_b)
usar_test(NAME trials_quick_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/trials/quick_study_test.sh ${CMAKE_BINARY_DIR}/bin/usar_trials
          ${CMAKE_BINARY_DIR}/trials_quick ${trials_domain_a},${trials_domain_b}
  LABELS dds trials TIMEOUT 300)
usar_test(NAME trials_csv_digest_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/trials/csv_digest_test.sh ${CMAKE_SOURCE_DIR}/trials/tools/csv_digest.sh
          ${CMAKE_BINARY_DIR}/trials_csv_digest LABELS trials)
usar_next_domain(trials_domain_c)
usar_next_domain(trials_domain_d)
usar_test(NAME trials_reproducible_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/trials/reproducible_trial_test.sh ${CMAKE_BINARY_DIR}/bin/usar_trials
          ${CMAKE_BINARY_DIR}/trials_reproducible ${trials_domain_c} ${trials_domain_d}
  LABELS dds trials TIMEOUT 600)
usar_next_domain(trials_domain_e)
usar_next_domain(trials_domain_f)
# Lockstep does not depend on the load: a controller, then the operator, stopped (SIGSTOP) for 5 s
# costs no timeout and changes no CSV; the control: past a 3-s wedged bound it is a named failure.
usar_test(NAME trials_lockstep_sigstop_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/trials/lockstep_sigstop_test.sh ${CMAKE_BINARY_DIR}/bin/usar_trials
          ${CMAKE_BINARY_DIR}/trials_lockstep_sigstop ${trials_domain_e} ${trials_domain_f}
  LABELS dds trials TIMEOUT 400)
usar_next_domain(trials_domain_g)
usar_next_domain(trials_domain_h)
# Lockstep does not depend on the load, measured: one teleoperated trial run twice, the second
# beside busy loops on every core; the CSVs (and the lockstep digests) must be identical.
usar_test(NAME trials_lockstep_load_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/trials/lockstep_load_test.sh ${CMAKE_BINARY_DIR}/bin/usar_trials
          ${CMAKE_BINARY_DIR}/bin/usar_lockstep_diff ${CMAKE_BINARY_DIR}/trials_lockstep_load
          ${trials_domain_g} ${trials_domain_h}
  LABELS dds trials TIMEOUT 240)
# open-defect: a test that shows a known, documented defect or harness race and fails some of
# the time; `./usar test` leaves these out, `./usar test -L open-defect` runs them (README).

