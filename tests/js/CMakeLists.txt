# JavaScript tests against the running system, with the packages operators'
# tools use (@foxglove/ws-protocol, @foxglove/omgidl-serialization, playwright-core).
function(usar_js_test name script)
  cmake_parse_arguments(ARG "" "TIMEOUT" "" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 180)
  endif()
  usar_test(NAME ${name} COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
            DDS TIMEOUT ${ARG_TIMEOUT} LABELS js ENVIRONMENT "NODE_PATH=${USAR_JS_DIR}/node_modules")
endfunction()

usar_js_test(js_foxglove_client_test foxglove_client_test.cjs TIMEOUT 180)
# Multi-host deployment in network namespaces (root only; ctest reports it skipped otherwise).
usar_js_test(js_netns_deployment_test netns_test.cjs TIMEOUT 400)
set_tests_properties(js_netns_deployment_test PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
