# Project-wide helpers: warnings, core-library purity, tests on isolated DDS domains.

# usar_warnings(target): the project's warning set (errors when USAR_WERROR=ON).
function(usar_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual)
  if(USAR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  target_compile_features(${target} PUBLIC cxx_std_17)
endfunction()

# usar_core_library(name SOURCES ... DEPENDS ...): a middleware-free core library.
# Cores may not link Fast DDS or yaml-cpp; this is checked here at configure time
# and by tests/architecture (which also greps the sources for includes).
function(usar_core_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  foreach(dep IN LISTS ARG_DEPENDS)
    if(dep MATCHES "fastrtps|fastcdr|yaml-cpp|usar_idl|usar_dds|usar_yaml|usar_profile")
      message(FATAL_ERROR "core library ${name} may not depend on ${dep}: cores stay middleware- and YAML-free")
    endif()
  endforeach()
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPENDS})
  usar_warnings(${name})
  set_property(GLOBAL APPEND PROPERTY USAR_CORE_LIBRARIES ${name})
endfunction()

# Each test process gets its own DDS domain so concurrent tests (ctest -j) and
# concurrent checkouts never talk to each other. Domains are handed out in
# order at configure time from USAR_TEST_DOMAIN_BASE (default 1; 0 is the default
# profile's, a running system's), skipping every domain whose 250 RTPS ports
# (7400 + 250 d .. + 249, common/core/rtps_ports.h; valid up to d = 232) lie in
# this host's ephemeral port range: there any process's outgoing socket can hold a
# domain's discovery port, and no participant of that domain can then bind it (a
# CI run failed so: Cyclone DDS "failed to bind to ANY:41400: address in use" on
# domain 136). With Linux's default 32768-60999 that leaves 0-100 and 215-232.
set(USAR_TEST_DOMAIN_BASE 1 CACHE STRING "First DDS domain id used by tests")
# The range is this host's (Linux's default if unreadable) unless USAR_EPHEMERAL_PORT_RANGE
# ("FIRST LAST") names the range of the host the tests will run on.
set(USAR_EPHEMERAL_PORT_RANGE "" CACHE STRING "The ephemeral port range of the test host (default: this host's)")
set(usar_range "32768 60999")
if(USAR_EPHEMERAL_PORT_RANGE)
  set(usar_range "${USAR_EPHEMERAL_PORT_RANGE}")
elseif(EXISTS /proc/sys/net/ipv4/ip_local_port_range)
  file(READ /proc/sys/net/ipv4/ip_local_port_range usar_range)
endif()
if(NOT usar_range MATCHES "^[ \t]*([0-9]+)[ \t]+([0-9]+)[ \t\n]*$")
  message(FATAL_ERROR "USAR_EPHEMERAL_PORT_RANGE: '${usar_range}' (allowed: two ports, 'FIRST LAST')")
endif()
set(usar_ephemeral_first ${CMAKE_MATCH_1})
set(usar_ephemeral_last ${CMAKE_MATCH_2})
# The domains tests may use, in the order they are handed out: from the base up to 232, then
# from 1 (never 0) up to below the base; first those whose ports are outside the ephemeral
# range, then (a host whose range leaves too few: a warning, not a failure) the others.
if(NOT USAR_TEST_DOMAIN_BASE MATCHES "^[0-9]+$" OR USAR_TEST_DOMAIN_BASE GREATER 232)
  message(FATAL_ERROR "USAR_TEST_DOMAIN_BASE: '${USAR_TEST_DOMAIN_BASE}' (allowed: 0 .. 232)")
endif()
set(usar_test_domains)
set(usar_test_domains_inside)
foreach(i RANGE 0 231)
  math(EXPR d "(${USAR_TEST_DOMAIN_BASE} + ${i} - 1) % 232 + 1")
  if(USAR_TEST_DOMAIN_BASE EQUAL 0)
    math(EXPR d "${i} + 1")
  endif()
  math(EXPR first "7400 + 250 * ${d}")
  math(EXPR last "${first} + 249")
  if(last LESS usar_ephemeral_first OR first GREATER usar_ephemeral_last)
    list(APPEND usar_test_domains ${d})
  else()
    list(APPEND usar_test_domains_inside ${d})
  endif()
endforeach()
list(LENGTH usar_test_domains usar_test_domains_outside)
list(APPEND usar_test_domains ${usar_test_domains_inside})
set_property(GLOBAL PROPERTY USAR_TEST_DOMAINS_LEFT ${usar_test_domains})
set_property(GLOBAL PROPERTY USAR_TEST_DOMAINS_GIVEN 0)

# usar_next_domain(var): the next of those domains. A domain inside the ephemeral range is given
# only once those outside are used up, with a warning (once); past all 232 the configure fails.
function(usar_next_domain out_var)
  get_property(left GLOBAL PROPERTY USAR_TEST_DOMAINS_LEFT)
  get_property(given GLOBAL PROPERTY USAR_TEST_DOMAINS_GIVEN)
  if(NOT left)
    message(FATAL_ERROR "no DDS domain left for tests: all 232 (1 .. 232) are given out")
  endif()
  if(given EQUAL usar_test_domains_outside)
    message(WARNING "tests now get DDS domains whose ports lie in this host's ephemeral port range "
                    "${usar_ephemeral_first}-${usar_ephemeral_last} (net.ipv4.ip_local_port_range): only "
                    "${usar_test_domains_outside} are outside it. Another process's socket can then hold a "
                    "test domain's discovery port and fail that test (docs/deployment.md, \"Ports and "
                    "firewalls\"); narrow the range or reserve the ports (net.ipv4.ip_local_reserved_ports)")
  endif()
  list(POP_FRONT left d)
  math(EXPR given "${given} + 1")
  set_property(GLOBAL PROPERTY USAR_TEST_DOMAINS_LEFT ${left})
  set_property(GLOBAL PROPERTY USAR_TEST_DOMAINS_GIVEN ${given})
  set(${out_var} ${d} PARENT_SCOPE)
endfunction()

# The order ctest starts tests in where it has no history of its own (a new machine: CI).
# With -j, ctest starts tests in descending COST; without COST or history, in the order they
# were added, so in a CI run from a fresh clone (21 Dec 2026) the two secure tests that share
# the dds_security lock started last and ran one after the other, with little beside them, for
# the last 4.5 of the 13 minutes. COST = seconds each took in that run; the RUN_SERIAL tests
# (which run alone, after the running ones end) go first, where nothing has to drain for them.
# ctest's own measurements (build/Testing/Temporary/CTestCostData.txt) replace these once
# it has run the tests here.
set(USAR_TEST_COSTS
    fuzz_build=10000 js_netns_deployment_test=9000
    security_dds_test=176 security_outsider_test=85 security_launch_test=77 soak_short_test=43 trials_reproducible_test=37
    integration_controller_route_test=35 js_console_ui_test=30 integration_launcher_test=30
    trials_lockstep_sigstop_test=26 launcher_summary_lines_test=26 controller_node_test=23
    js_console_scale_test=19 js_console_e2e_test=18 integration_durable_test=18
    integration_intervention_test=16 sim_loop_bench_smoke=15)

# usar_test(NAME name COMMAND cmd... [LABELS ...] [TIMEOUT s] [DDS]): a ctest test.
# DDS tests get USAR_DOMAIN=<unique id> in their environment.
function(usar_test)
  cmake_parse_arguments(ARG "DDS;RUN_SERIAL" "NAME;TIMEOUT;WORKING_DIRECTORY" "COMMAND;LABELS;ENVIRONMENT" ${ARGN})
  if(NOT ARG_WORKING_DIRECTORY)
    set(ARG_WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  endif()
  add_test(NAME ${ARG_NAME} COMMAND ${ARG_COMMAND} WORKING_DIRECTORY ${ARG_WORKING_DIRECTORY})
  set(env "USAR_SOURCE_DIR=${CMAKE_SOURCE_DIR}" "USAR_BUILD_DIR=${CMAKE_BINARY_DIR}" ${ARG_ENVIRONMENT})
  if(ARG_DDS)
    usar_next_domain(domain)
    list(APPEND env "USAR_DOMAIN=${domain}")
    list(APPEND ARG_LABELS dds)
  endif()
  set_tests_properties(${ARG_NAME} PROPERTIES ENVIRONMENT "${env}")
  if(ARG_LABELS)
    set_tests_properties(${ARG_NAME} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
  if(ARG_TIMEOUT)
    set_tests_properties(${ARG_NAME} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  endif()
  if(ARG_RUN_SERIAL)
    set_tests_properties(${ARG_NAME} PROPERTIES RUN_SERIAL TRUE)
  endif()
  foreach(entry IN LISTS USAR_TEST_COSTS)
    if(entry MATCHES "^${ARG_NAME}=([0-9]+)$")
      set_tests_properties(${ARG_NAME} PROPERTIES COST ${CMAKE_MATCH_1})
      set_property(GLOBAL APPEND PROPERTY USAR_TEST_COSTS_APPLIED ${ARG_NAME})
    endif()
  endforeach()
endfunction()

# usar_gtest(name SOURCES ... LINK ... [DDS] [TIMEOUT s] [LABELS ...]): one GoogleTest
# binary registered as one ctest test (its cases are counted in the gtest output).
function(usar_gtest name)
  cmake_parse_arguments(ARG "DDS;RUN_SERIAL" "TIMEOUT" "SOURCES;LINK;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} GTest::gtest GTest::gmock GTest::gtest_main)
  usar_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set(extra)
  if(ARG_DDS)
    list(APPEND extra DDS)
  endif()
  if(ARG_RUN_SERIAL)
    list(APPEND extra RUN_SERIAL)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  usar_test(NAME ${name} COMMAND $<TARGET_FILE:${name}> --gtest_color=no
            TIMEOUT ${ARG_TIMEOUT} LABELS ${ARG_LABELS} ${extra})
endfunction()

# usar_benchmark(name SOURCES ... LINK ...): a Google Benchmark binary (not a test;
# `./usar bench` runs them). A smoke test runs each once with a tiny time budget
# so a broken benchmark is caught, but no timing is asserted.
function(usar_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} benchmark::benchmark)
  usar_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  usar_test(NAME ${name}_smoke COMMAND $<TARGET_FILE:${name}> --benchmark_min_time=0.001
            TIMEOUT 300 LABELS bench-smoke)
endfunction()

# usar_check_test_costs(): every test USAR_TEST_COSTS names exists (a renamed test would
# silently lose its place at the front).
function(usar_check_test_costs)
  get_property(applied GLOBAL PROPERTY USAR_TEST_COSTS_APPLIED)
  foreach(entry IN LISTS USAR_TEST_COSTS)
    string(REGEX REPLACE "=.*" "" name "${entry}")
    if(NOT name IN_LIST applied)
      message(FATAL_ERROR "cmake/UsarTargets.cmake: USAR_TEST_COSTS names ${name}, which is not a test")
    endif()
  endforeach()
endfunction()
